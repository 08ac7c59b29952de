// RunEstimators on flight logs: the filter driven by the real simulator (noiseless log converges to
// the true wind; irregular GNSS with dropouts), and bad input (missing streams and columns named,
// non-finite samples skipped and counted, too-short logs rejected).
#include "core/estimation/run_estimators.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "core/atmosphere/isa.h"
#include "core/common/error.h"
#include "core/metrics/metrics.h"
#include "core/sim/scenario.h"
#include "core/sim/simulator.h"
#include "tests/testing/error_of.h"

namespace aerosens {
namespace {

std::string Config(const std::string& rel) {
  return std::string(AEROSENS_SOURCE_DIR) + "/configs/" + rel;
}

Scenario ShortSteady(double duration_s) {
  Scenario s = LoadScenario(Config("scenarios/steady.yaml"));
  s.sim.duration_s = duration_s;
  return s;
}

void MakeNoiseless(Scenario* s) {
  s->wind.turbulence.enabled = false;
  SensorOptions& o = s->sensors;
  o.ins.gyro_noise_rad_s = 0.0;
  o.ins.attitude_noise_rad = 0.0;
  o.ins.accel_noise_m_s2 = 0.0;
  o.gnss.velocity_noise_m_s = 0.0;
  o.airspeed.noise_m_s = 0.0;
  o.vanes.noise_rad = 0.0;
}

using ::aerosens::testing::ErrorOf;

void ExpectSameSeries(const EstimateSeries& a, const EstimateSeries& b, const std::string& name) {
  EXPECT_EQ(a.status, b.status) << name;
  EXPECT_EQ(a.reason, b.reason) << name;
  EXPECT_EQ(a.t, b.t) << name;
  EXPECT_EQ(a.wn, b.wn) << name;
  EXPECT_EQ(a.we, b.we) << name;
  EXPECT_EQ(a.wd, b.wd) << name;
  EXPECT_EQ(a.airspeed, b.airspeed) << name;
  EXPECT_EQ(a.alpha, b.alpha) << name;
  EXPECT_EQ(a.beta, b.beta) << name;
  EXPECT_EQ(a.cl, b.cl) << name;
  EXPECT_EQ(a.cd, b.cd) << name;
}

TEST(RunEstimators, NoiselessLogConvergesToTheTrueWind) {
  Scenario s = ShortSteady(40.0);
  MakeNoiseless(&s);
  const FlightLog log = Simulate(s, 1);
  const Estimates e = RunEstimators(log, s.truth_aircraft, EstimatorOptions{});
  ASSERT_EQ(e.ekf.status, "ok") << e.ekf.reason;
  // The filter starts from the measurements (airspeed along the lift-inverted alpha, zero
  // sideslip), so its initial wind is off; after convergence it must sit on the truth (steady: 5,
  // 5, -1).
  const std::size_t n = e.ekf.size();
  ASSERT_GT(n, 3000u);
  double max_err = 0.0;
  for (std::size_t i = n - 1000; i < n; ++i) {
    max_err = std::max({max_err, std::abs(e.ekf.wn[i] - 5.0), std::abs(e.ekf.we[i] - 5.0),
                        std::abs(e.ekf.wd[i] + 1.0)});
  }
  EXPECT_LT(max_err, 0.02);
  const WindMetrics m = ComputeWindMetrics(e.ekf, log.truth, log.ins.t.front(), MetricsOptions{});
  EXPECT_LT(m.rmse_hspeed, 0.02);
  EXPECT_LT(m.rmse_vertical, 0.02);
  EXPECT_NEAR(m.mean_alpha_deg, m.true_mean_alpha_deg, 0.01);
  EXPECT_NEAR(m.mean_CL, m.true_mean_CL, 1e-3);
  EXPECT_NEAR(m.mean_CD, m.true_mean_CD, 1e-4);
  // The direct calculation is exact up to GNSS interpolation on noiseless data.
  const WindMetrics d =
      ComputeWindMetrics(e.direct, log.truth, log.ins.t.front(), MetricsOptions{});
  EXPECT_LT(d.rmse_hspeed, 0.02);
}

// Estimates reused for a second, shorter log with other samples (as a sweep thread reuses them)
// equal those of a fresh run on that log: nothing of the first run survives.
TEST(RunEstimators, ReusedEstimatesEqualAFreshRun) {
  Scenario s = ShortSteady(30.0);
  const FlightLog first = Simulate(s, 1);
  s.sim.duration_s = 12.0;
  FlightLog second = Simulate(s, 2);
  second.ins.ax[40] = std::numeric_limits<double>::quiet_NaN();  // a skipped accelerometer row
  Estimates reused;
  RunEstimatorsInto(first, s.truth_aircraft, EstimatorOptions{}, &reused);
  ASSERT_GT(reused.ekf.size(), second.ins.size());
  RunEstimatorsInto(second, s.truth_aircraft, EstimatorOptions{}, &reused);
  const Estimates fresh = RunEstimators(second, s.truth_aircraft, EstimatorOptions{});
  ExpectSameSeries(reused.ekf, fresh.ekf, "ekf");
  ExpectSameSeries(reused.ekf_amae, fresh.ekf_amae, "ekf_amae");
  ExpectSameSeries(reused.direct, fresh.direct, "direct");
  ExpectSameSeries(reused.ekf_offsets, fresh.ekf_offsets, "ekf_offsets");
  ExpectSameSeries(reused.ekf_offsets_amae, fresh.ekf_offsets_amae, "ekf_offsets_amae");
  ASSERT_EQ(reused.offsets.size(), fresh.offsets.size());
  for (std::size_t k = 0; k < fresh.offsets.size(); ++k) {
    EXPECT_EQ(reused.offsets[k].name, fresh.offsets[k].name);
    EXPECT_EQ(reused.offsets[k].value, fresh.offsets[k].value);
    EXPECT_EQ(reused.offsets[k].sigma, fresh.offsets[k].sigma);
  }
  EXPECT_EQ(reused.ekf_offsets_diagnostics.steps, fresh.ekf_offsets_diagnostics.steps);
  EXPECT_EQ(reused.ekf_offsets_diagnostics.sigma_wd, fresh.ekf_offsets_diagnostics.sigma_wd);
  const EkfDiagnostics& a = reused.ekf_diagnostics;
  const EkfDiagnostics& b = fresh.ekf_diagnostics;
  EXPECT_EQ(a.u, b.u);
  EXPECT_EQ(a.theta, b.theta);
  EXPECT_EQ(a.sigma_wd, b.sigma_wd);
  for (int k = 0; k < kNumEkfSensors; ++k) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_EQ(a.nis[i].size(), b.nis[i].size()) << k;
    // NIS is NaN where a sensor was not fused: NaN counts as equal to NaN here.
    for (std::size_t j = 0; j < std::min(a.nis[i].size(), b.nis[i].size()); ++j)
      EXPECT_EQ(std::isnan(a.nis[i][j]) ? 0.0 : a.nis[i][j],
                std::isnan(b.nis[i][j]) ? 0.0 : b.nis[i][j]);
    EXPECT_EQ(a.fusions[i], b.fusions[i]) << k;
    EXPECT_EQ(a.skipped_rows[i], b.skipped_rows[i]) << k;
  }
  EXPECT_EQ(a.skipped_rows[static_cast<std::size_t>(EkfSensor::kAccel)], 1);
  EXPECT_EQ(a.steps, b.steps);
  EXPECT_EQ(a.skipped_ins_samples, b.skipped_ins_samples);
  EXPECT_EQ(a.held_controls, b.held_controls);
  EXPECT_EQ(a.rho_kg_m3, b.rho_kg_m3);
  EXPECT_EQ(a.rho_source, b.rho_source);
}

TEST(RunEstimators, IrregularGnssWithDropoutsAtFiveHertz) {
  Scenario s = ShortSteady(40.0);
  s.sensors.gnss.rate_hz = 5.0;
  s.sensors.gnss.dropout_probability = 0.3;
  s.sensors.gnss.timestamp_jitter_s = 0.05;
  const FlightLog log = Simulate(s, 2);
  ASSERT_LT(log.gnss.size(), 160u);  // 200 epochs, about 30 % lost
  const Estimates e = RunEstimators(log, s.truth_aircraft, EstimatorOptions{});
  ASSERT_EQ(e.ekf.status, "ok") << e.ekf.reason;
  EXPECT_EQ(e.ekf_diagnostics.fusions[static_cast<int>(EkfSensor::kGnss)],
            static_cast<std::int64_t>(log.gnss.size()) - 1);
  const WindMetrics m = ComputeWindMetrics(e.ekf, log.truth, log.ins.t.front(), MetricsOptions{});
  EXPECT_LT(m.rmse_hspeed, 0.25);
  EXPECT_LT(m.rmse_hdir_deg, 2.5);
  EXPECT_LT(m.rmse_vertical, 0.25);
  EXPECT_NEAR(e.ekf_diagnostics.mean_nis[static_cast<int>(EkfSensor::kGnss)], 3.0, 1.0);
}

TEST(RunEstimators, NeverReadsTruthOrVanes) {
  const Scenario s = ShortSteady(15.0);
  FlightLog log = Simulate(s, 3);
  const Estimates a = RunEstimators(log, s.truth_aircraft, EstimatorOptions{});
  log.truth = TruthStream{};
  log.vanes = VaneStream{};
  const Estimates b = RunEstimators(log, s.truth_aircraft, EstimatorOptions{});
  EXPECT_EQ(a.ekf.wn, b.ekf.wn);
  EXPECT_EQ(a.ekf.wd, b.ekf.wd);
  EXPECT_EQ(a.ekf_amae.we, b.ekf_amae.we);
  EXPECT_EQ(b.direct.status, "unavailable");
}

TEST(RunEstimators, NonFiniteSamplesAreSkippedAndCounted) {
  const Scenario s = ShortSteady(20.0);
  FlightLog log = Simulate(s, 4);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  log.gnss.vn[50] = nan;
  log.gnss.vd[60] = inf;
  log.ins.ax[500] = nan;
  log.ins.psi[700] = nan;
  log.ins.q[900] = -inf;
  log.airspeed.v[1000] = nan;
  log.controls.delta_e[1100] = nan;
  log.ins.t[1200] = nan;  // a sample with a bad timestamp is skipped as a whole
  const Estimates e = RunEstimators(log, s.truth_aircraft, EstimatorOptions{});
  ASSERT_EQ(e.ekf.status, "ok") << e.ekf.reason;
  const EkfDiagnostics& d = e.ekf_diagnostics;
  EXPECT_EQ(d.skipped_rows[static_cast<int>(EkfSensor::kGnss)], 2);
  EXPECT_EQ(d.skipped_rows[static_cast<int>(EkfSensor::kAccel)], 1);
  EXPECT_EQ(d.skipped_rows[static_cast<int>(EkfSensor::kAttitude)], 1);
  EXPECT_EQ(d.skipped_rows[static_cast<int>(EkfSensor::kRates)], 1);
  EXPECT_EQ(d.skipped_rows[static_cast<int>(EkfSensor::kAirspeed)], 1);
  EXPECT_EQ(d.held_controls, 1);
  EXPECT_EQ(d.skipped_ins_samples, 1);
  EXPECT_EQ(e.ekf.size(), log.ins.size() - 1);
  for (std::size_t i = 0; i < e.ekf.size(); ++i) {
    ASSERT_TRUE(std::isfinite(e.ekf.wn[i]) && std::isfinite(e.ekf.we[i]) &&
                std::isfinite(e.ekf.wd[i]) && std::isfinite(e.ekf.cl[i]) &&
                std::isfinite(e.ekf.cd[i]))
        << "sample " << i;
    ASSERT_TRUE(std::isfinite(e.ekf_amae.wn[i])) << "sample " << i;
  }
}

TEST(RunEstimators, DivergenceStopsTheRunWithAStatus) {
  const Scenario s = ShortSteady(10.0);
  const FlightLog log = Simulate(s, 8);
  Aircraft absurd = s.truth_aircraft;
  absurd.params[kTp] = 1e306;  // thrust overflows: the state goes non-finite
  const Estimates e = RunEstimators(log, absurd, EstimatorOptions{});
  EXPECT_EQ(e.ekf.status, "diverged");
  EXPECT_NE(e.ekf.reason.find("non-finite"), std::string::npos) << e.ekf.reason;
  EXPECT_LT(e.ekf.size(), log.ins.size());
  for (std::size_t i = 0; i < e.ekf.size(); ++i) ASSERT_TRUE(std::isfinite(e.ekf.wn[i]));
  EXPECT_EQ(e.ekf_amae.status, "diverged");
  const WindMetrics m = ComputeWindMetrics(e.ekf, log.truth, log.ins.t.front(), MetricsOptions{});
  EXPECT_EQ(m.status, "diverged");
  EXPECT_TRUE(std::isnan(m.rmse_vertical));
}

TEST(RunEstimators, MissingStreamsAndColumnsAreNamed) {
  const Scenario s = ShortSteady(5.0);
  const FlightLog good = Simulate(s, 5);
  const Aircraft& ac = s.truth_aircraft;
  {
    FlightLog log = good;
    log.gnss = GnssStream{};
    EXPECT_NE(ErrorOf([&] { RunEstimators(log, ac, EstimatorOptions{}); }).find("'gnss'"),
              std::string::npos);
  }
  {
    FlightLog log = good;
    log.controls = ControlStream{};
    EXPECT_NE(ErrorOf([&] { RunEstimators(log, ac, EstimatorOptions{}); }).find("'controls'"),
              std::string::npos);
  }
  {
    FlightLog log = good;
    log.airspeed.v.clear();
    const std::string msg = ErrorOf([&] { RunEstimators(log, ac, EstimatorOptions{}); });
    EXPECT_NE(msg.find("'airspeed' column 'v'"), std::string::npos) << msg;
  }
  {
    FlightLog log = good;
    log.ins.theta.pop_back();
    const std::string msg = ErrorOf([&] { RunEstimators(log, ac, EstimatorOptions{}); });
    EXPECT_NE(msg.find("column 'theta'"), std::string::npos) << msg;
  }
}

TEST(RunEstimators, TooShortLogIsAnError) {
  Scenario s = ShortSteady(0.05);  // 5 INS samples at 100 Hz
  const FlightLog log = Simulate(s, 6);
  const std::string msg =
      ErrorOf([&] { RunEstimators(log, s.truth_aircraft, EstimatorOptions{}); });
  EXPECT_NE(msg.find("too short"), std::string::npos) << msg;
}

TEST(RunEstimators, NoUsableGnssBeforeTheEndIsAnError) {
  const Scenario s = ShortSteady(5.0);
  FlightLog log = Simulate(s, 7);
  for (double& v : log.gnss.vn) v = std::numeric_limits<double>::quiet_NaN();
  const std::string msg =
      ErrorOf([&] { RunEstimators(log, s.truth_aircraft, EstimatorOptions{}); });
  EXPECT_NE(msg.find("cannot initialise"), std::string::npos) << msg;
}

TEST(RunEstimators, AirDensityFromMetadataOrIsaAltitude) {
  FlightLog log;
  EkfOptions o;
  o.altitude_m = 1000.0;
  std::string source;
  EXPECT_DOUBLE_EQ(EstimatorAirDensity(log, o, &source), IsaDensity(1000.0));
  EXPECT_NE(source.find("ISA"), std::string::npos);
  log.metadata["density_kg_m3"] = "1.1";
  EXPECT_DOUBLE_EQ(EstimatorAirDensity(log, o, &source), 1.1);
  log.metadata["density_kg_m3"] = "thick";
  EXPECT_THROW(EstimatorAirDensity(log, o), InputError);
}

}  // namespace
}  // namespace aerosens
