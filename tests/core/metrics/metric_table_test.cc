// The metric table is the one list of metrics: every WindMetrics metric field is in it exactly once,
// names are unique, units and digits are of the documented kinds, and the consumers that read it
// (the NaN fill of a failed estimate, the run JSON) cover every row.
#include "core/metrics/metric_table.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <string>

#include "core/estimation/estimator_table.h"
#include "core/evaluation/evaluate.h"

namespace aerosens {
namespace {

TEST(MetricTable, NamesUniqueUnitsKnownFieldsDistinct) {
  std::set<std::string_view> names;
  std::set<const void*> fields;
  WindMetrics m;
  for (const MetricInfo& info : kMetrics) {
    EXPECT_TRUE(names.insert(info.name).second) << info.name;
    EXPECT_TRUE(fields.insert(&(m.*info.field)).second) << info.name << " shares a field";
    EXPECT_TRUE(info.unit == "m/s" || info.unit == "deg" || info.unit == "1/rad" ||
                info.unit.empty())
        << info.name;
    EXPECT_FALSE(info.label.empty()) << info.name;
    EXPECT_GE(info.digits, 0);
    // Names carry their angle unit (docs/file-formats.md): _deg metrics are in degrees.
    if (info.name.find("_deg") != std::string_view::npos) {
      EXPECT_EQ(info.unit, "deg") << info.name;
    }
    EXPECT_EQ(MetricIndex(info.name), static_cast<std::size_t>(&info - kMetrics.data()));
  }
  // Every double of WindMetrics is a metric (the struct's other members are the two sample counts
  // and the status, reason and consistency strings).
  EXPECT_EQ(fields.size() * sizeof(double) + 2 * sizeof(std::int64_t) + 3 * sizeof(std::string),
            sizeof(WindMetrics));
  EXPECT_FALSE(MetricIndex("not_a_metric").has_value());
  EXPECT_EQ(FindMetric("not_a_metric"), nullptr);
}

TEST(MetricTable, FailedEstimateIsNaNInEveryMetric) {
  EstimateSeries est;
  est.status = "diverged";
  est.reason = "test";
  TruthStream truth;
  truth.t = {0.0};
  for (auto* v : {&truth.wn, &truth.we, &truth.wd, &truth.wn_profile, &truth.we_profile,
                  &truth.wd_profile, &truth.alpha, &truth.cl, &truth.cd})
    v->push_back(0.0);
  const WindMetrics m = ComputeWindMetrics(est, truth, 0.0, {});
  for (const MetricInfo& info : kMetrics) EXPECT_TRUE(std::isnan(m.*info.field)) << info.name;
}

TEST(MetricTable, RunJsonHasEveryMetricOfEveryEstimator) {
  RunResult r;
  for (const EstimatorInfo& e : kEstimators) r.estimators[std::string(e.name)] = WindMetrics{};
  const std::string json = RunResultToJson(r);
  for (const EstimatorInfo& e : kEstimators)
    EXPECT_NE(json.find("\"" + std::string(e.name) + "\": {"), std::string::npos) << e.name;
  for (const MetricInfo& info : kMetrics)
    EXPECT_NE(json.find("\"" + std::string(info.name) + "\":"), std::string::npos) << info.name;
}

}  // namespace
}  // namespace aerosens
