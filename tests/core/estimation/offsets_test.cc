// The EKF with coefficient-offset states on simulated flights: on the excited identification log
// with a wrong CL0 and CD0 in the estimator's model the offsets converge to the model error (truth
// minus model) within 3 sigma when the prediction is fine enough, and keep a maneuver bias with the
// default 10 ms prediction; in steady level flight the pitching-moment model pins the CL0 offset
// (unless Cm0 is estimated too); the default Taylor state step settles where a converged
// integration does; the plain EKF's output does not depend on the offsets
// filter; every subset of coefficients runs; SummariseOffsets.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/common/error.h"
#include "core/estimation/run_estimators.h"
#include "core/metrics/metrics.h"
#include "core/sim/scenario.h"
#include "core/sim/simulator.h"
#include "tests/testing/error_of.h"

namespace aerosens {
namespace {

std::string Config(const std::string& rel) {
  return std::string(AEROSENS_SOURCE_DIR) + "/configs/" + rel;
}

constexpr double kCL0Error = 0.05;   // estimator model minus truth
constexpr double kCD0Error = 0.004;  // estimator model minus truth

Aircraft WrongModel(const Aircraft& truth) {
  Aircraft a = truth;
  a.params[kCL0] += kCL0Error;
  a.params[kCD0] += kCD0Error;
  return a;
}

const OffsetSeries& Find(const Estimates& e, const std::string& name) {
  for (const OffsetSeries& o : e.offsets) {
    if (o.name == name) return o;
  }
  throw std::runtime_error("no offset " + name);
}

// The identification scenario (120 s of maneuvers), simulated once.
const Scenario& Identification() {
  static const Scenario s = LoadScenario(Config("scenarios/identification.yaml"));
  return s;
}
const FlightLog& IdentificationLog() {
  static const FlightLog log = Simulate(Identification(), 1);
  return log;
}

// With the prediction sub-stepped at 1 ms the discretisation error of the prediction is negligible
// and the offsets land on the model error.
TEST(EkfOffsets, ConvergeToTheModelErrorOnTheIdentificationLog) {
  const FlightLog& log = IdentificationLog();
  EstimatorOptions options;
  options.offsets.state_integration = OffsetOptions::StateIntegration::kEuler;
  options.offsets.max_prediction_step_s = 0.001;
  const Estimates e = RunEstimators(log, WrongModel(Identification().truth_aircraft), options);
  ASSERT_EQ(e.ekf_offsets.status, "ok") << e.ekf_offsets.reason;
  ASSERT_EQ(e.offsets.size(), 2u);
  EXPECT_EQ(e.offsets[0].name, "CL0");
  EXPECT_EQ(e.offsets[1].name, "CD0");
  for (const OffsetSeries& o : e.offsets) ASSERT_EQ(o.size(), e.ekf_offsets.size());
  const OffsetSeries& cl0 = Find(e, "CL0");
  const OffsetSeries& cd0 = Find(e, "CD0");
  // The offset is what must be added to the model: truth - model = -error.
  EXPECT_NEAR(cl0.value.back(), -kCL0Error, 3.0 * cl0.sigma.back());
  EXPECT_NEAR(cd0.value.back(), -kCD0Error, 3.0 * cd0.sigma.back());
  // Learned, not just inside a wide prior.
  EXPECT_LT(cl0.sigma.back(), 0.02 * cl0.prior_sigma);
  EXPECT_LT(cd0.sigma.back(), 0.02 * cd0.prior_sigma);
  // The summary of the last minute agrees.
  const std::vector<OffsetSummary> summary = SummariseOffsets(e, log.ins.t.front() + 60.0);
  ASSERT_EQ(summary.size(), 2u);
  EXPECT_EQ(summary[0].name, "CL0");
  EXPECT_NEAR(summary[0].mean_after_settling, -kCL0Error, 3.0 * summary[0].final_sigma);
  EXPECT_NEAR(summary[1].mean_after_settling, -kCD0Error, 3.0 * summary[1].final_sigma);
  EXPECT_EQ(summary[0].final_sigma, cl0.sigma.back());
  EXPECT_EQ(summary[1].prior_sigma, 0.01);
  EXPECT_GT(summary[0].samples_after_settling, 5000u);
}

// With a 10 ms forward-Euler prediction (the plain EKF's step) the maneuvers' fast dynamics leave a
// prediction error that the offsets absorb: measured with the true model, CL0 +0.010 and CD0
// +0.0009 (20 and 25 % of the errors here; 1 ms sub-steps cut it to 0.0006 and 0.0002; hence the
// offsets filter's default sub-step of 5 ms). The offsets still remove most of the model error from
// the wind.
TEST(EkfOffsets, TenMillisecondPredictionLeavesAManeuverBias) {
  const FlightLog& log = IdentificationLog();
  EstimatorOptions options;
  options.offsets.state_integration = OffsetOptions::StateIntegration::kEuler;
  options.offsets.max_prediction_step_s = 0.01;
  const Estimates e = RunEstimators(log, WrongModel(Identification().truth_aircraft), options);
  ASSERT_EQ(e.ekf_offsets.status, "ok") << e.ekf_offsets.reason;
  EXPECT_NEAR(Find(e, "CL0").value.back(), -kCL0Error, 0.3 * kCL0Error);
  EXPECT_NEAR(Find(e, "CD0").value.back(), -kCD0Error, 0.35 * kCD0Error);
  const double t0 = log.ins.t.front();
  const WindMetrics plain = ComputeWindMetrics(e.ekf, log.truth, t0, MetricsOptions{});
  const WindMetrics offsets = ComputeWindMetrics(e.ekf_offsets, log.truth, t0, MetricsOptions{});
  EXPECT_LT(offsets.rmse_hspeed, 0.5 * plain.rmse_hspeed);              // measured 0.19 vs 0.62 m/s
  EXPECT_LT(std::abs(offsets.bias_wn), 0.5 * std::abs(plain.bias_wn));  // 0.12 vs 0.43 m/s
}

// With the true model, what the offsets settle at is a bias of the filter, part of it the mean's
// integration error over the maneuvers. Forward Euler converges as its sub-step shrinks; in 0.25 ms
// sub-steps it stands for the exact integration. Measured (seed 1, means after 60 s), CL0 and CD0:
// -0.00069 and -0.00015 so integrated, +0.0038 and +0.00026 in 5 ms Euler sub-steps, -0.00098 and
// -0.00018 with the default Taylor step, whose integration error in the offsets is thus a
// sixteenth of 5 ms Euler's.
TEST(EkfOffsets, TaylorStateStepSettlesWhereAConvergedIntegrationDoes) {
  const FlightLog& log = IdentificationLog();
  const double settled = log.ins.t.front() + 60.0;
  const auto settled_offsets = [&](OffsetOptions::StateIntegration integration, double step_s) {
    EstimatorOptions options;
    options.offsets.state_integration = integration;
    options.offsets.max_prediction_step_s = step_s;
    const Estimates e = RunEstimators(log, Identification().truth_aircraft, options);
    EXPECT_EQ(e.ekf_offsets.status, "ok") << e.ekf_offsets.reason;
    return SummariseOffsets(e, settled);
  };
  using Integration = OffsetOptions::StateIntegration;
  const std::vector<OffsetSummary> taylor =
      settled_offsets(OffsetOptions{}.state_integration, 0.005);
  const std::vector<OffsetSummary> euler_5ms = settled_offsets(Integration::kEuler, 0.005);
  const std::vector<OffsetSummary> converged = settled_offsets(Integration::kEuler, 0.00025);
  ASSERT_EQ(taylor.size(), 2u);
  ASSERT_EQ(euler_5ms.size(), 2u);
  ASSERT_EQ(converged.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    const double reference = converged[i].mean_after_settling;
    const double taylor_error = std::abs(taylor[i].mean_after_settling - reference);
    const double euler_error = std::abs(euler_5ms[i].mean_after_settling - reference);
    std::printf("%s: converged %.6g, taylor %.6g, euler 5 ms %.6g\n", taylor[i].name.c_str(),
                reference, taylor[i].mean_after_settling, euler_5ms[i].mean_after_settling);
    EXPECT_LT(taylor_error, 0.1 * euler_error) << taylor[i].name;
  }
  // The bias itself is small against the model errors the offsets are there for (0.05, 0.004).
  EXPECT_LT(std::abs(taylor[0].mean_after_settling), 0.03 * kCL0Error);
  EXPECT_LT(std::abs(taylor[1].mean_after_settling), 0.06 * kCD0Error);
}

// In the filter's model the angle of attack is tied to the elevator by the pitching-moment balance
// (the gyros see q_dot = 0 in steady flight, so Cm0 + Cmalpha alpha + Cmde delta_e + ... = 0):
// steady level flight therefore pins alpha, and with it the CL0 offset through the accelerometer's
// lift, however little the flight is excited. The price is that the CL0 offset is only as good as
// the pitching-moment model: a Cm0 error e moves it by e CLalpha / Cmalpha.
TEST(EkfOffsets, SteadyFlightPinsTheCL0OffsetThroughThePitchingMoment) {
  Scenario s = LoadScenario(Config("scenarios/steady.yaml"));
  s.sim.duration_s = 60.0;
  const FlightLog log = Simulate(s, 1);
  {
    const Estimates e = RunEstimators(log, s.truth_aircraft, EstimatorOptions{});
    ASSERT_EQ(e.ekf_offsets.status, "ok") << e.ekf_offsets.reason;
    const OffsetSeries& cl0 = Find(e, "CL0");
    EXPECT_LT(cl0.sigma.back(), 0.02 * cl0.prior_sigma);  // measured 0.0066
    EXPECT_NEAR(cl0.value.back(), 0.0, 3.0 * cl0.sigma.back());
  }
  {
    constexpr double kCm0Error = 0.002;
    Aircraft model = s.truth_aircraft;
    model.params[kCm0] += kCm0Error;
    const Estimates e = RunEstimators(log, model, EstimatorOptions{});
    const double expected = kCm0Error * model.params[kCLalpha] / model.params[kCmalpha];
    EXPECT_NEAR(Find(e, "CL0").value.back(), expected, 0.1 * std::abs(expected));  // -0.064
  }
  {
    // With Cm0 estimated as well the pitching moment no longer pins alpha: only weak, second-order
    // effects of the turbulence (alpha and airspeed variations) separate CL0 from alpha and the
    // vertical wind, and its sigma stays above a tenth of its prior (measured 0.13 after 60 s), 19
    // times the sigma above.
    EstimatorOptions options;
    options.offsets.coefficients[3] = {true, 1.0e-5, 0.01};  // Cm0
    const Estimates e = RunEstimators(log, s.truth_aircraft, options);
    ASSERT_EQ(e.offsets.size(), 3u);
    const OffsetSeries& cl0 = Find(e, "CL0");
    EXPECT_GT(cl0.sigma.back(), 0.05 * cl0.prior_sigma);
  }
}

TEST(EkfOffsets, ThePlainEkfDoesNotDependOnTheOffsetsFilter) {
  Scenario s = LoadScenario(Config("scenarios/steady.yaml"));
  s.sim.duration_s = 15.0;
  const FlightLog log = Simulate(s, 2);
  const Aircraft model = WrongModel(s.truth_aircraft);
  EstimatorOptions disabled;
  disabled.offsets.enabled = false;
  const Estimates with = RunEstimators(log, model, EstimatorOptions{});
  const Estimates without = RunEstimators(log, model, disabled);
  EXPECT_EQ(with.ekf.wn, without.ekf.wn);
  EXPECT_EQ(with.ekf.we, without.ekf.we);
  EXPECT_EQ(with.ekf.wd, without.ekf.wd);
  EXPECT_EQ(with.ekf.cl, without.ekf.cl);
  EXPECT_EQ(with.ekf_amae.wd, without.ekf_amae.wd);
  EXPECT_EQ(with.ekf_diagnostics.sigma_wd, without.ekf_diagnostics.sigma_wd);
  EXPECT_EQ(with.ekf_offsets.status, "ok");
  EXPECT_EQ(with.ekf_offsets.size(), with.ekf.size());
  EXPECT_NE(with.ekf_offsets.wd, with.ekf.wd);
  EXPECT_EQ(without.ekf_offsets.status, "unavailable");
  EXPECT_EQ(without.ekf_offsets_amae.status, "unavailable");
  EXPECT_NE(without.ekf_offsets.reason.find("disabled"), std::string::npos);
  EXPECT_EQ(without.ekf_offsets.size(), 0u);
  EXPECT_TRUE(without.offsets.empty());
  EXPECT_TRUE(SummariseOffsets(without, 0.0).empty());
}

TEST(EkfOffsets, EveryCoefficientSubsetRuns) {
  Scenario s = LoadScenario(Config("scenarios/steady.yaml"));
  s.sim.duration_s = 5.0;
  const FlightLog log = Simulate(s, 3);
  for (int k = 1; k <= kNumOffsetCoefficients; ++k) {
    OffsetOptions o;
    for (int i = 0; i < kNumOffsetCoefficients; ++i)
      o.coefficients[static_cast<std::size_t>(i)] = {i < k, 1e-4, 0.05};
    EstimateSeries series;
    EkfDiagnostics diag;
    std::vector<OffsetSeries> offsets;
    RunEkfOffsets(log, s.truth_aircraft, EkfOptions{}, o, &series, &diag, &offsets);
    EXPECT_EQ(series.status, "ok") << k << ": " << series.reason;
    ASSERT_EQ(offsets.size(), static_cast<std::size_t>(k));
    EXPECT_EQ(offsets.back().name, OffsetCoefficientName(k - 1));
    EXPECT_EQ(offsets.back().size(), series.size());
    EXPECT_EQ(offsets.back().sigma.front(), 0.05);
  }
  OffsetOptions none;
  none.enabled = false;
  EstimateSeries series;
  EkfDiagnostics diag;
  std::vector<OffsetSeries> offsets;
  const std::string msg = ::aerosens::testing::ErrorOf(
      [&] { RunEkfOffsets(log, s.truth_aircraft, EkfOptions{}, none, &series, &diag, &offsets); });
  EXPECT_NE(msg.find("1 to 5"), std::string::npos) << msg;
}

TEST(EkfOffsets, SummaryAveragesFromTheSettlingTime) {
  Estimates e;
  e.ekf_offsets.t = {0.0, 1.0, 2.0, 3.0};
  OffsetSeries o;
  o.name = "CD0";
  o.prior_sigma = 0.01;
  o.value = {1.0, 2.0, 4.0, 6.0};
  o.sigma = {0.01, 0.008, 0.005, 0.004};
  e.offsets.push_back(o);
  const std::vector<OffsetSummary> s = SummariseOffsets(e, 2.0);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].name, "CD0");
  EXPECT_DOUBLE_EQ(s[0].mean_after_settling, 5.0);
  EXPECT_EQ(s[0].samples_after_settling, 2u);
  EXPECT_EQ(s[0].final_sigma, 0.004);
  EXPECT_EQ(s[0].prior_sigma, 0.01);
  EXPECT_TRUE(std::isnan(SummariseOffsets(e, 10.0)[0].mean_after_settling));
}

}  // namespace
}  // namespace aerosens
