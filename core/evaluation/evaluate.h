// The single-run evaluation that `aerosens run` and the sweep engine share: estimators
// on a flight log with truth, then the metrics of each estimator.
//
// Sweeps call Simulate once per (scenario, truth model, seed) and EvaluateLog once per estimator
// variant on that log (common random numbers); RunScenario is the convenience Simulate +
// EvaluateLog.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "core/aircraft/aircraft.h"
#include "core/estimation/estimator_options.h"
#include "core/estimation/run_estimators.h"
#include "core/flight_log/flight_log.h"
#include "core/metrics/metrics.h"

namespace aerosens {

struct Scenario;

inline constexpr int kRunResultFormatVersion = 1;

struct RunResult {
  std::map<std::string, WindMetrics> estimators;  // by name (core/estimation/estimator_table.h)
  // EKF health: mean NIS per sensor (keys "gnss", "airspeed", "rates", "attitude", "accel").
  std::map<std::string, double> ekf_mean_nis;
  std::string scenario;    // log metadata "scenario" when present
  std::uint64_t seed = 0;  // log metadata "seed" when present
};

// The truth model's parameters recorded by the simulator in the log's metadata (truth_<name>), NaN
// for those the log does not have (a real flight, or a log written before they were recorded).
std::array<double, kNumParams> TruthParameters(const FlightLog& log);

// Runs the estimators and computes their metrics. The log must have truth (InputError otherwise).
// The metrics start after metrics_options.settling_time_s, or at the log's metadata
// metrics_start_s (a scenario's calibration block) when that is later.
// `estimates` (optional) receives the estimator time series; its buffers are reused, so a caller
// evaluating many logs (a sweep thread) should pass the same object each time.
RunResult EvaluateLog(const FlightLog& log, const Aircraft& estimator_aircraft,
                      const EstimatorOptions& estimator_options,
                      const MetricsOptions& metrics_options, Estimates* estimates = nullptr);

// Simulate(scenario, seed) followed by EvaluateLog. `log` and `estimates` (optional) receive the
// simulated log and the estimates.
RunResult RunScenario(const Scenario& scenario, const Aircraft& estimator_aircraft,
                      const EstimatorOptions& estimator_options, std::uint64_t seed,
                      const MetricsOptions& metrics_options = {}, FlightLog* log = nullptr,
                      Estimates* estimates = nullptr);

// {"format_version": 1, "scenario": ..., "seed": ..., "estimators": {"direct": M, "ekf": M,
//  "ekf_amae": M}, "ekf_mean_nis": {...}} with M the metrics of core/metrics/metric_table.h, then
// samples, samples_all, status and reason (docs/file-formats.md).
// Where the numbers of one `aerosens run` come from: metrics.json's "provenance"
// (docs/file-formats.md, "Run metrics JSON"), as study.json records it for a sweep.
struct RunProvenance {
  struct Config {
    std::string source;  // how it was chosen, e.g. "--estimator", "scenario", "built-in defaults"
    std::string path;    // the file ("" for built-in defaults or a mapping inline in the scenario)
    std::string hash;    // FNV-1a of the file's canonical YAML tree, as study.json's config hashes
  };
  Config scenario, estimator_config, estimator_aircraft;
  std::vector<std::string> errors;  // the --error values applied to the estimator's aircraft
  double settling_time_s = 0.0;
  std::uint64_t seed = 0;
};

// With `provenance`, the JSON gains a "provenance" object (and the aerosens version and revision).
std::string RunResultToJson(const RunResult& result, const RunProvenance* provenance = nullptr);

}  // namespace aerosens
