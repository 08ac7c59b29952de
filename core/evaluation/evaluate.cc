#include "core/evaluation/evaluate.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "core/common/csv.h"
#include "core/common/error.h"
#include "core/common/json.h"
#include "core/common/version.h"
#include "core/estimation/estimator_table.h"
#include "core/metrics/metric_table.h"

namespace aerosens {
namespace {

void WriteMetrics(const WindMetrics& m, JsonWriter* j) {
  j->BeginObject();
  for (const MetricInfo& info : kMetrics) j->Field(info.name, m.*info.field);
  j->Field("samples", m.samples);
  j->Field("samples_all", m.samples_all);
  j->Field("status", m.status);
  j->Field("reason", m.reason);
  j->Field("consistency", m.consistency);
  j->EndObject();
}

}  // namespace

std::array<double, kNumParams> TruthParameters(const FlightLog& log) {
  std::array<double, kNumParams> v;
  v.fill(std::numeric_limits<double>::quiet_NaN());
  for (int p = 0; p < kNumParams; ++p) {
    const auto it =
        log.metadata.find("truth_" + std::string(kParamNames[static_cast<std::size_t>(p)]));
    if (it == log.metadata.end()) continue;
    if (const std::optional<double> x = ParseDouble(it->second))
      v[static_cast<std::size_t>(p)] = *x;
  }
  return v;
}

RunResult EvaluateLog(const FlightLog& log, const Aircraft& estimator_aircraft,
                      const EstimatorOptions& estimator_options,
                      const MetricsOptions& metrics_options, Estimates* estimates) {
  if (!log.has_truth()) {
    throw InputError(
        "evaluation needs a flight log with truth columns; this log has none (use `aerosens "
        "estimate`)");
  }
  Estimates local;
  Estimates& e = estimates ? *estimates : local;
  RunEstimatorsInto(log, estimator_aircraft, estimator_options, &e);
  const double t0 = log.ins.t.front();
  // A scenario's metrics_start_s (a calibration block) moves the start of the metrics further.
  MetricsOptions metrics = metrics_options;
  if (auto it = log.metadata.find("metrics_start_s"); it != log.metadata.end()) {
    const std::optional<double> start = ParseDouble(it->second);
    if (!start || !std::isfinite(*start) || *start < 0.0) {
      throw InputError("flight log metadata metrics_start_s: '" + it->second +
                       "' is not a non-negative number");
    }
    metrics.settling_time_s = std::max(metrics.settling_time_s, *start - t0);
  }
  RunResult r;
  r.estimators["direct"] = ComputeWindMetrics(e.direct, log.truth, t0, metrics);
  r.estimators["ekf"] = ComputeWindMetrics(e.ekf, log.truth, t0, metrics);
  r.estimators["ekf_amae"] = ComputeWindMetrics(e.ekf_amae, log.truth, t0, metrics);
  r.estimators["ekf_offsets"] = ComputeWindMetrics(e.ekf_offsets, log.truth, t0, metrics);
  r.estimators["ekf_offsets_amae"] = ComputeWindMetrics(e.ekf_offsets_amae, log.truth, t0, metrics);
  // The verdict and the offsets belong to a filter: its AMAE-smoothed output shares them.
  const double t_settled = t0 + metrics.settling_time_s;
  const NisConsistency consistency =
      AssessNisConsistency(e.ekf.t, e.ekf_diagnostics.nis, t_settled, metrics.consistency);
  SetNisConsistency(consistency, &r.estimators["ekf"]);
  SetNisConsistency(consistency, &r.estimators["ekf_amae"]);
  const std::array<double, kNumParams> truth_params = TruthParameters(log);
  for (auto& [name, m] : r.estimators) {
    const EstimatorInfo* info = FindEstimator(name);
    if (info != nullptr && info->uses_model)
      SetLiftErrorShare(truth_params, estimator_aircraft, &m);
  }
  if (e.ekf_offsets.status == "ok") {
    const NisConsistency offsets_consistency = AssessNisConsistency(
        e.ekf_offsets.t, e.ekf_offsets_diagnostics.nis, t_settled, metrics.consistency);
    const std::vector<OffsetSummary> offsets = SummariseOffsets(e, t_settled);
    for (const char* name : {"ekf_offsets", "ekf_offsets_amae"}) {
      SetNisConsistency(offsets_consistency, &r.estimators[name]);
      SetOffsetMetrics(offsets, truth_params, estimator_aircraft, &r.estimators[name]);
    }
  }
  for (int s = 0; s < kNumEkfSensors; ++s) {
    r.ekf_mean_nis[EkfSensorName(static_cast<EkfSensor>(s))] =
        e.ekf_diagnostics.mean_nis[static_cast<std::size_t>(s)];
  }
  if (auto it = log.metadata.find("scenario"); it != log.metadata.end()) r.scenario = it->second;
  if (auto it = log.metadata.find("seed"); it != log.metadata.end()) {
    if (auto v = ParseInt64(it->second); v && *v >= 0) r.seed = static_cast<std::uint64_t>(*v);
  }
  return r;
}

namespace {
void WriteConfig(const std::string& key, const RunProvenance::Config& c, JsonWriter* j) {
  j->Key(key);
  j->BeginObject();
  j->Field("source", c.source);
  j->Field("path", c.path);
  j->Field("hash", c.hash);
  j->EndObject();
}
}  // namespace

std::string RunResultToJson(const RunResult& result, const RunProvenance* provenance) {
  JsonWriter j(2);
  j.BeginObject();
  j.Field("format_version", kRunResultFormatVersion);
  j.Field("scenario", result.scenario);
  j.Field("seed", result.seed);
  j.Key("estimators");
  j.BeginObject();
  for (const EstimatorInfo& estimator : kEstimators) {
    const auto it = result.estimators.find(std::string(estimator.name));
    if (it == result.estimators.end()) continue;
    j.Key(estimator.name);
    WriteMetrics(it->second, &j);
  }
  j.EndObject();
  j.Key("ekf_mean_nis");
  j.BeginObject();
  for (const auto& [sensor, nis] : result.ekf_mean_nis) j.Field(sensor, nis);
  j.EndObject();
  if (provenance != nullptr) {
    j.Key("provenance");
    j.BeginObject();
    j.Field("aerosens_version", std::string(Version()));
    j.Field("git_revision", std::string(GitRevision()));
    WriteConfig("scenario", provenance->scenario, &j);
    WriteConfig("estimator_config", provenance->estimator_config, &j);
    WriteConfig("estimator_aircraft", provenance->estimator_aircraft, &j);
    j.Key("errors");
    j.BeginArray(true);
    for (const std::string& e : provenance->errors) j.Value(e);
    j.EndArray();
    j.Field("settling_time_s", provenance->settling_time_s);
    j.Field("seed", provenance->seed);
    j.EndObject();
  }
  j.EndObject();
  return j.TakeString();
}

}  // namespace aerosens
