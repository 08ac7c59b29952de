// Scenario-level claims of the estimator (issue "The aerodynamic-model EKF, AMAE, ..."), on a
// reduced run so that the test stays fast: the four shipped scenarios shortened to 60 s, seeds 1
// and 2, default sensors, turbulence and estimator settings. The full 10-seed, 90 s table is in
// docs/method.md (scripts/method_results.sh).
//   - the EKF without vanes beats the direct calculation with vanes on all three wind metrics;
//   - EKF against the total wind: hspeed RMSE <= 0.2 m/s, direction <= 2 deg, vertical <= 0.2 m/s;
//   - AMAE lowers the RMSE against the profile in the steady scenario;
//   - model errors: estimated alpha moves opposite to a CL0 error, estimated C_D with a CD0 error
//   (small
//     and large errors), and the vertical RMSE is smallest at zero error.
#include "core/evaluation/evaluate.h"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <map>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/estimation/default_configs.h"
#include "core/sim/scenario.h"
#include "core/sim/simulator.h"

namespace aerosens {
namespace {

std::string Config(const std::string& rel) {
  return std::string(AEROSENS_SOURCE_DIR) + "/configs/" + rel;
}

constexpr int kSeeds = 2;
constexpr double kDurationS = 60.0;

struct ScenarioLogs {
  Scenario scenario;
  std::vector<FlightLog> logs;
};

class EvaluateTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    logs_ = new std::map<std::string, ScenarioLogs>();
    for (const char* name : {"steady", "linear", "abrupt", "sinusoidal"}) {
      ScenarioLogs& s = (*logs_)[name];
      s.scenario = LoadScenario(Config(std::string("scenarios/") + name + ".yaml"));
      s.scenario.sim.duration_s = kDurationS;
      for (int seed = 1; seed <= kSeeds; ++seed)
        s.logs.push_back(Simulate(s.scenario, static_cast<std::uint64_t>(seed)));
    }
  }
  static void TearDownTestSuite() {
    delete logs_;
    logs_ = nullptr;
  }

  // Mean over the seeds of each estimator's metrics.
  static std::map<std::string, WindMetrics> MeanMetrics(const std::string& scenario,
                                                        const Aircraft& estimator_aircraft) {
    const ScenarioLogs& s = logs_->at(scenario);
    std::map<std::string, WindMetrics> mean;
    for (const FlightLog& log : s.logs) {
      const RunResult r =
          EvaluateLog(log, estimator_aircraft, DefaultEstimatorOptions(), MetricsOptions{});
      for (const auto& [name, m] : r.estimators) {
        EXPECT_EQ(m.status, "ok") << scenario << " " << name << ": " << m.reason;
        WindMetrics& acc = mean[name];
        for (auto field :
             {&WindMetrics::rmse_hspeed, &WindMetrics::rmse_hdir_deg, &WindMetrics::rmse_vertical,
              &WindMetrics::rmse_profile_hspeed, &WindMetrics::rmse_profile_hdir_deg,
              &WindMetrics::rmse_profile_vertical, &WindMetrics::mean_alpha_deg,
              &WindMetrics::mean_CD, &WindMetrics::mean_CL}) {
          acc.*field += m.*field / kSeeds;
        }
      }
    }
    return mean;
  }

  static std::map<std::string, ScenarioLogs>* logs_;
};

std::map<std::string, ScenarioLogs>* EvaluateTest::logs_ = nullptr;

TEST_F(EvaluateTest, EkfWithoutVanesBeatsDirectWithVanesAndMeetsTheTargets) {
  for (const char* name : {"steady", "linear", "abrupt", "sinusoidal"}) {
    SCOPED_TRACE(name);
    const auto m = MeanMetrics(name, logs_->at(name).scenario.truth_aircraft);
    const WindMetrics& ekf = m.at("ekf");
    const WindMetrics& direct = m.at("direct");
    EXPECT_LT(ekf.rmse_hspeed, direct.rmse_hspeed);
    EXPECT_LT(ekf.rmse_hdir_deg, direct.rmse_hdir_deg);
    EXPECT_LT(ekf.rmse_vertical, direct.rmse_vertical);
    EXPECT_LE(ekf.rmse_hspeed, 0.2);
    EXPECT_LE(ekf.rmse_hdir_deg, 2.0);
    EXPECT_LE(ekf.rmse_vertical, 0.2);
  }
}

TEST_F(EvaluateTest, AmaeLowersTheProfileErrorInTheSteadyScenario) {
  const auto m = MeanMetrics("steady", logs_->at("steady").scenario.truth_aircraft);
  EXPECT_LT(m.at("ekf_amae").rmse_profile_hspeed, m.at("ekf").rmse_profile_hspeed);
  EXPECT_LT(m.at("ekf_amae").rmse_profile_hdir_deg, m.at("ekf").rmse_profile_hdir_deg);
  EXPECT_LT(m.at("ekf_amae").rmse_profile_vertical, m.at("ekf").rmse_profile_vertical);
}

TEST_F(EvaluateTest, ModelErrorsMoveAlphaAndDragTheExpectedWay) {
  const Aircraft nominal = logs_->at("steady").scenario.truth_aircraft;
  const auto at = [&](const char* coefficient, double error) {
    Aircraft ac = nominal;
    ac.Set(coefficient, ac.Get(coefficient) + error);
    return MeanMetrics("steady", ac).at("ekf");
  };
  const WindMetrics zero = at("CL0", 0.0);
  for (double e : {0.03, 0.15}) {
    SCOPED_TRACE("CL0 error " + std::to_string(e));
    const WindMetrics up = at("CL0", +e);
    const WindMetrics down = at("CL0", -e);
    EXPECT_LT(up.mean_alpha_deg, zero.mean_alpha_deg);
    EXPECT_GT(down.mean_alpha_deg, zero.mean_alpha_deg);
    EXPECT_GT(up.rmse_vertical, zero.rmse_vertical);
    EXPECT_GT(down.rmse_vertical, zero.rmse_vertical);
  }
  for (double e : {0.002, 0.01}) {
    SCOPED_TRACE("CD0 error " + std::to_string(e));
    const WindMetrics up = at("CD0", +e);
    const WindMetrics down = at("CD0", -e);
    EXPECT_GT(up.mean_CD, zero.mean_CD);
    EXPECT_LT(down.mean_CD, zero.mean_CD);
    EXPECT_GT(up.rmse_vertical, zero.rmse_vertical);
    EXPECT_GT(down.rmse_vertical, zero.rmse_vertical);
  }
}

// The innovation-consistency verdict: silent with the right model in every scenario, raised by
// the model errors that the study's detection targets name, on the groups that a lift error
// (airspeed) and a drag error (accelerometer) reach.
TEST_F(EvaluateTest, ConsistencyVerdictFlagsModelErrorsOnly) {
  for (const char* name : {"steady", "linear", "abrupt", "sinusoidal"}) {
    for (const FlightLog& log : logs_->at(name).logs) {
      const RunResult r = EvaluateLog(log, logs_->at(name).scenario.truth_aircraft,
                                      DefaultEstimatorOptions(), MetricsOptions{});
      for (const char* est : {"ekf", "ekf_amae"}) {
        const WindMetrics& m = r.estimators.at(est);
        EXPECT_EQ(m.consistency, "ok") << name << " " << est;
        EXPECT_EQ(m.nis_inconsistent, 0.0);
        EXPECT_NEAR(m.nis_ratio_airspeed, 1.0, 0.1) << name;
        EXPECT_NEAR(m.nis_ratio_attitude, 1.0, 0.1) << name;
      }
      EXPECT_EQ(r.estimators.at("direct").consistency, "");
      EXPECT_TRUE(std::isnan(r.estimators.at("direct").nis_inconsistent));
    }
  }
  const Aircraft nominal = logs_->at("steady").scenario.truth_aircraft;
  const auto verdict = [&](const char* coefficient, double error, const FlightLog& log) {
    Aircraft ac = nominal;
    ac.Set(coefficient, ac.Get(coefficient) + error);
    return EvaluateLog(log, ac, DefaultEstimatorOptions(), MetricsOptions{}).estimators.at("ekf");
  };
  for (const FlightLog& log : logs_->at("steady").logs) {
    for (double e : {-0.06, 0.06}) {
      const WindMetrics m = verdict("CL0", e, log);
      EXPECT_EQ(m.nis_inconsistent, 1.0) << "CL0 " << e;
      EXPECT_NE(m.consistency.find("airspeed"), std::string::npos) << m.consistency;
    }
    for (double e : {-0.006, 0.006}) {
      const WindMetrics m = verdict("CD0", e, log);
      EXPECT_EQ(m.nis_inconsistent, 1.0) << "CD0 " << e;
      EXPECT_NE(m.consistency.find("accel"), std::string::npos) << m.consistency;
    }
    EXPECT_EQ(verdict("CLalpha", 1.0, log).nis_inconsistent, 1.0);
    EXPECT_EQ(verdict("CLalpha", -1.0, log).nis_inconsistent, 1.0);
  }
}

// ekf_offsets in the run metrics: the true offset comes from the truth model the simulator records
// in the log, the estimate reaches it, and the wind errors stay those of a right model.
TEST_F(EvaluateTest, OffsetsFilterLearnsTheModelErrorAndKeepsTheWindRight) {
  const Aircraft nominal = logs_->at("steady").scenario.truth_aircraft;
  Aircraft wrong = nominal;
  wrong.Set("CL0", nominal.Get("CL0") + 0.06);
  wrong.Set("CD0", nominal.Get("CD0") + 0.004);
  for (const FlightLog& log : logs_->at("steady").logs) {
    EXPECT_EQ(TruthParameters(log)[kCL0], nominal.Get("CL0"));
    const RunResult right = EvaluateLog(log, nominal, DefaultEstimatorOptions(), MetricsOptions{});
    const RunResult r = EvaluateLog(log, wrong, DefaultEstimatorOptions(), MetricsOptions{});
    const WindMetrics& m = r.estimators.at("ekf_offsets");
    ASSERT_EQ(m.status, "ok") << m.reason;
    EXPECT_NEAR(m.offset_CL0_true, -0.06, 1e-12);
    EXPECT_NEAR(m.offset_CD0_true, -0.004, 1e-12);
    EXPECT_NEAR(m.offset_CL0, -0.06, 0.005);
    EXPECT_NEAR(m.offset_CD0, -0.004, 0.0005);
    EXPECT_LT(m.offset_CL0_sigma_ratio, 0.1);
    EXPECT_TRUE(std::isnan(m.offset_CLalpha));  // not estimated by default
    EXPECT_EQ(r.estimators.at("ekf_offsets_amae").offset_CL0, m.offset_CL0);
    // The plain EKF pays for the error; the offsets filter stays within 15 % of the right model.
    const WindMetrics& plain_right = right.estimators.at("ekf");
    EXPECT_GT(r.estimators.at("ekf").rmse_hspeed, 3.0 * plain_right.rmse_hspeed);
    EXPECT_LT(m.rmse_hspeed, 1.15 * plain_right.rmse_hspeed);
    EXPECT_LT(m.rmse_vertical, 1.15 * plain_right.rmse_vertical);
    EXPECT_EQ(m.consistency, "ok");
    EXPECT_TRUE(std::isnan(r.estimators.at("ekf").offset_CL0));
  }
}

TEST_F(EvaluateTest, ResultJsonHasTheDocumentedForm) {
  const ScenarioLogs& s = logs_->at("abrupt");
  const RunResult r = EvaluateLog(s.logs.front(), s.scenario.truth_aircraft,
                                  DefaultEstimatorOptions(), MetricsOptions{});
  EXPECT_EQ(r.scenario, "abrupt");
  EXPECT_EQ(r.seed, 1u);
  const YAML::Node j = YAML::Load(RunResultToJson(r));
  EXPECT_EQ(j["format_version"].as<int>(), 1);
  EXPECT_EQ(j["scenario"].as<std::string>(), "abrupt");
  EXPECT_EQ(j["seed"].as<int>(), 1);
  for (const char* name : {"direct", "ekf", "ekf_amae"}) {
    const YAML::Node m = j["estimators"][name];
    ASSERT_TRUE(m.IsMap()) << name;
    for (const char* key :
         {"rmse_hspeed", "rmse_hdir_deg", "rmse_vertical", "rmse_profile_hspeed",
          "rmse_profile_hdir_deg", "rmse_profile_vertical", "mean_alpha_deg", "mean_CL", "mean_CD",
          "true_mean_alpha_deg", "true_mean_CL", "true_mean_CD", "bias_wn", "bias_we", "bias_wd"}) {
      ASSERT_TRUE(m[key].IsDefined()) << name << "." << key;
      EXPECT_DOUBLE_EQ(m[key].as<double>(), m[key].as<double>());
    }
    EXPECT_EQ(m["status"].as<std::string>(), "ok");
  }
  EXPECT_DOUBLE_EQ(j["estimators"]["ekf"]["rmse_vertical"].as<double>(),
                   r.estimators.at("ekf").rmse_vertical);
  EXPECT_TRUE(j["ekf_mean_nis"]["gnss"].IsDefined());
}

TEST_F(EvaluateTest, DeterministicAndNeedsTruth) {
  const ScenarioLogs& s = logs_->at("linear");
  const EstimatorOptions o = DefaultEstimatorOptions();
  const RunResult a = EvaluateLog(s.logs[1], s.scenario.truth_aircraft, o, MetricsOptions{});
  const RunResult b = EvaluateLog(s.logs[1], s.scenario.truth_aircraft, o, MetricsOptions{});
  EXPECT_EQ(RunResultToJson(a), RunResultToJson(b));
  FlightLog no_truth = s.logs[1];
  no_truth.truth = TruthStream{};
  EXPECT_THROW(EvaluateLog(no_truth, s.scenario.truth_aircraft, o, MetricsOptions{}), InputError);
}

TEST_F(EvaluateTest, RunScenarioIsSimulatePlusEvaluateLog) {
  Scenario sc = logs_->at("steady").scenario;
  sc.sim.duration_s = 20.0;
  FlightLog log;
  const RunResult r =
      RunScenario(sc, sc.truth_aircraft, DefaultEstimatorOptions(), 9, MetricsOptions{}, &log);
  EXPECT_EQ(r.seed, 9u);
  const RunResult again =
      EvaluateLog(Simulate(sc, 9), sc.truth_aircraft, DefaultEstimatorOptions(), MetricsOptions{});
  EXPECT_EQ(RunResultToJson(r), RunResultToJson(again));
  EXPECT_NEAR(log.ins.t.back(), 20.0, 0.011);
}

}  // namespace
}  // namespace aerosens
