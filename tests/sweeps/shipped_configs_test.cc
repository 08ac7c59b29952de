// Every shipped config loads, and the studies of docs/method.md plan the designs they document.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "core/estimation/estimator_options.h"
#include "core/evaluation/evaluate.h"
#include "core/sim/scenario.h"
#include "core/sim/simulator.h"
#include "sweeps/study_model.h"

namespace aerosens::sweeps {
namespace {

namespace fs = std::filesystem;
const fs::path kConfigs = fs::path(AEROSENS_SOURCE_DIR) / "configs";

TEST(ShippedConfigs, EveryScenarioEstimatorAndStudyLoads) {
  int n = 0;
  for (const auto& e : fs::directory_iterator(kConfigs / "scenarios")) {
    EXPECT_NO_THROW(LoadScenario(e.path())) << e.path();
    ++n;
  }
  for (const auto& e : fs::directory_iterator(kConfigs / "estimators")) {
    EXPECT_NO_THROW(LoadEstimatorOptions(e.path())) << e.path();
    ++n;
  }
  for (const auto& e : fs::directory_iterator(kConfigs / "sweeps")) {
    EXPECT_NO_THROW(StudyModel(LoadStudySpec(e.path())).BuildPlan()) << e.path();
    ++n;
  }
  EXPECT_GE(n, 14);  // 6 scenarios, 3 estimator configs, 5 studies
}

TEST(ShippedConfigs, RobustAndTuningStudiesHaveTheirDocumentedDesigns) {
  const StudyPlan robust =
      StudyModel(LoadStudySpec(kConfigs / "sweeps" / "robust_study.yaml")).BuildPlan();
  // In each of the two scenarios: its nominal, 10 CL0, 5 CLalpha and 10 CD0 levels besides it.
  EXPECT_EQ(robust.num_points(), 2u * 26u);
  EXPECT_EQ(robust.seeds.size(), 16u);
  EXPECT_EQ(robust.estimators,
            (std::vector<std::string>{"direct", "ekf", "ekf_amae", "ekf_offsets"}));
  EXPECT_EQ(robust.point_scenario.front(), "survey");
  EXPECT_EQ(robust.point_scenario[25], "survey");
  EXPECT_EQ(robust.point_scenario[26], "steady");
  EXPECT_EQ(robust.design.tags[26].block, "nominal");
  // The first CL0 level again, in the second scenario.
  EXPECT_EQ(robust.design.values[27], (std::vector<double>{1, -0.15, 0, 0}));
  const StudyPlan tuning =
      StudyModel(LoadStudySpec(kConfigs / "sweeps" / "tuning_split.yaml")).BuildPlan();
  EXPECT_EQ(tuning.num_points(), 6u * 7u);
  const EstimatorOptions trust =
      LoadEstimatorOptions(kConfigs / "estimators" / "trust_airspeed.yaml");
  EXPECT_EQ(trust.ekf.sigma_airspeed_m_s, 0.05);
  const EstimatorOptions lift =
      LoadEstimatorOptions(kConfigs / "estimators" / "offsets_with_lift_slope.yaml");
  EXPECT_EQ(lift.offsets.Count(), 3);
}

// The survey's metrics cover the legs after its calibration block: sim.metrics_start_s reaches the
// log's metadata and moves the start of every metric.
TEST(ShippedConfigs, SurveyMetricsCoverTheLegsOnly) {
  Scenario survey = LoadScenario(kConfigs / "scenarios" / "survey.yaml");
  EXPECT_EQ(survey.sim.metrics_start_s, 125.0);
  EXPECT_GE(survey.sim.duration_s - 120.0, 180.0);  // at least 3 minutes of legs
  survey.sim.duration_s = 140.0;                    // the block and 15 s of the first leg
  const FlightLog log = Simulate(survey, 1);
  EXPECT_EQ(log.metadata.at("metrics_start_s"), "125");
  EstimatorOptions options;
  options.offsets.enabled = false;
  const RunResult r = EvaluateLog(log, survey.truth_aircraft, options, MetricsOptions{});
  const WindMetrics& m = r.estimators.at("ekf");
  ASSERT_EQ(m.status, "ok") << m.reason;
  // INS at 100 Hz from t = 0.01: samples at 125.00 ... 140.00.
  EXPECT_NEAR(static_cast<double>(m.samples), 1501.0, 1.0);
  EXPECT_GT(m.samples_all, 13900);
}

}  // namespace
}  // namespace aerosens::sweeps
