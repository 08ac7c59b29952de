// The multirate RK4 (core/sim/integrator.h), the default, against the scheme before it (rk4_fixed:
// RK4 at 1 kHz): the same wind field for a seed, the trajectory within the tolerances stated in
// docs/simulator.md ("Integration") over a 90 s flight in turbulence and over the 120 s
// identification flight (3-2-1-1, doublets, multisines, two orbits); the plan and the scenario key.
#include "core/sim/integrator.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "core/common/error.h"
#include "core/math/rotations.h"
#include "core/sim/scenario.h"
#include "core/sim/simulator.h"

namespace aerosens {
namespace {

std::filesystem::path ScenarioPath(const std::string& name) {
  return std::filesystem::path(AEROSENS_SOURCE_DIR) / "configs" / "scenarios" / (name + ".yaml");
}

// Largest differences between two logged truths of the same run (same times), whole run.
struct TruthDifference {
  double airspeed_m_s = 0.0;
  double alpha_rad = 0.0;
  double beta_rad = 0.0;
  double attitude_rad = 0.0;  // largest of psi (wrapped), theta, phi
  double position_m = 0.0;    // 3-D
  double wind_m_s = 0.0;      // the wind at the aircraft, 3-D
};

TruthDifference Compare(const TruthStream& a, const TruthStream& b) {
  EXPECT_EQ(a.size(), b.size());
  TruthDifference d;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    EXPECT_EQ(a.t[i], b.t[i]);
    d.airspeed_m_s = std::max(d.airspeed_m_s, std::abs(a.airspeed[i] - b.airspeed[i]));
    d.alpha_rad = std::max(d.alpha_rad, std::abs(a.alpha[i] - b.alpha[i]));
    d.beta_rad = std::max(d.beta_rad, std::abs(a.beta[i] - b.beta[i]));
    d.attitude_rad = std::max({d.attitude_rad, std::abs(WrapPi(a.psi[i] - b.psi[i])),
                               std::abs(a.theta[i] - b.theta[i]), std::abs(a.phi[i] - b.phi[i])});
    d.position_m =
        std::max(d.position_m, std::hypot(a.pn[i] - b.pn[i], a.pe[i] - b.pe[i], a.pd[i] - b.pd[i]));
    d.wind_m_s =
        std::max(d.wind_m_s, std::hypot(a.wn[i] - b.wn[i], a.we[i] - b.we[i], a.wd[i] - b.wd[i]));
  }
  return d;
}

struct Flights {
  FlightLog multirate, fixed;
  SimulationSummary multirate_summary, fixed_summary;
};

Flights FlyBoth(Scenario scenario, std::uint64_t seed) {
  Flights f;
  scenario.sim.integrator = IntegratorOptions{};  // the default
  f.multirate = Simulate(scenario, seed, &f.multirate_summary);
  scenario.sim.integrator.method = IntegratorMethod::kRk4Fixed;
  f.fixed = Simulate(scenario, seed, &f.fixed_summary);
  return f;
}

void Print(const std::string& what, const TruthDifference& d) {
  std::printf(
      "%s: airspeed %.3g m/s, alpha %.3g deg, beta %.3g deg, attitude %.3g deg, "
      "position %.3g m, wind %.3g m/s\n",
      what.c_str(), d.airspeed_m_s, d.alpha_rad / kDegToRad, d.beta_rad / kDegToRad,
      d.attitude_rad / kDegToRad, d.position_m, d.wind_m_s);
}

// The tolerances of docs/simulator.md ("Integration"): the largest difference at any logged sample
// (100 Hz), whole run. Level flight in turbulence differs by about a fifth of these; the
// identification maneuvers (12 deg elevator multisteps, orbits) by about half, most in the sharpest
// elevator multisteps, where the controls held for 2 ms instead of 1 ms matter most.
struct Tolerances {
  double airspeed_m_s;
  double angle_rad;  // alpha, beta, psi, theta, phi
  double position_m;
};
constexpr Tolerances kLevelFlight{1e-3, 0.005 * kDegToRad, 0.005};
constexpr Tolerances kManeuvers{5e-3, 0.1 * kDegToRad, 0.02};

void ExpectWithinTolerances(const Flights& f, const Tolerances& tol, const std::string& what) {
  // The scheme the run used is the one asked for.
  EXPECT_EQ(f.multirate_summary.integrator, IntegratorMethod::kRk4Multirate);
  EXPECT_DOUBLE_EQ(f.multirate_summary.integration_step_s, 0.002);
  EXPECT_EQ(f.fixed_summary.integrator, IntegratorMethod::kRk4Fixed);
  EXPECT_EQ(f.multirate.metadata.at("integrator"), "rk4_multirate");
  EXPECT_EQ(f.fixed.metadata.at("integrator"), "rk4_fixed");
  const TruthDifference d = Compare(f.multirate.truth, f.fixed.truth);
  Print(what, d);
  // The same random draws: the wind field is the same, so is the wind at every logged sample.
  EXPECT_EQ(d.wind_m_s, 0.0);
  EXPECT_EQ(f.multirate_summary.mean_gust_m_s, f.fixed_summary.mean_gust_m_s);
  EXPECT_EQ(f.multirate_summary.max_gust_m_s, f.fixed_summary.max_gust_m_s);
  EXPECT_LE(d.airspeed_m_s, tol.airspeed_m_s);
  EXPECT_LE(d.alpha_rad, tol.angle_rad);
  EXPECT_LE(d.beta_rad, tol.angle_rad);
  EXPECT_LE(d.attitude_rad, tol.angle_rad);
  EXPECT_LE(d.position_m, tol.position_m);
  // Every logged stream has the same samples at the same times.
  EXPECT_EQ(f.multirate.ins.t, f.fixed.ins.t);
  EXPECT_EQ(f.multirate.gnss.t, f.fixed.gnss.t);
  EXPECT_EQ(f.multirate.airspeed.t, f.fixed.airspeed.t);
  EXPECT_EQ(f.multirate.vanes.t, f.fixed.vanes.t);
}

TEST(Rk4Multirate, MatchesRk4FixedOverTheSteadyFlightInTurbulence) {
  const Scenario s = LoadScenario(ScenarioPath("steady"));
  ASSERT_TRUE(s.wind.turbulence.enabled);
  ASSERT_DOUBLE_EQ(s.sim.duration_s, 90.0);
  for (std::uint64_t seed : {1u, 2u}) {
    ExpectWithinTolerances(FlyBoth(s, seed), kLevelFlight, "steady, seed " + std::to_string(seed));
  }
}

TEST(Rk4Multirate, MatchesRk4FixedOverTheIdentificationManeuvers) {
  const Scenario s = LoadScenario(ScenarioPath("identification"));
  ASSERT_FALSE(s.maneuvers.items.empty());
  ExpectWithinTolerances(FlyBoth(s, 3), kManeuvers, "identification, seed 3");
}

TEST(Rk4Multirate, DefaultFallsBackToRk4FixedOffTheStepGrid) {
  Scenario s = LoadScenario(ScenarioPath("steady"));
  s.sim.duration_s = 2.0;
  s.sensors.gnss.timestamp_jitter_s = 0.005;  // GNSS epochs at odd sim steps
  SimulationSummary summary;
  const FlightLog log = Simulate(s, 1, &summary);
  EXPECT_EQ(summary.integrator, IntegratorMethod::kRk4Fixed);
  EXPECT_EQ(log.metadata.at("integrator"), "rk4_fixed");
  EXPECT_EQ(summary.num_integration_steps, 2000);
  // Asked for explicitly, the same step is an error naming the key and the reason.
  s.sim.integrator.step_s = 0.002;
  try {
    Simulate(s, 1);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.integrator.step_s"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("timestamp_jitter_s"), std::string::npos) << e.what();
  }
}

TEST(IntegrationPlan, FollowsTheOptionsAndTheSampleGrid) {
  const SensorOptions sensors;  // 100 Hz INS, airspeed; 10 Hz GNSS
  const IntegrationPlan def = PlanIntegration({}, 0.001, 90000, sensors, "c");
  EXPECT_EQ(def.method, IntegratorMethod::kRk4Multirate);
  EXPECT_EQ(def.substeps, 2);
  EXPECT_DOUBLE_EQ(def.step_s, 0.002);
  IntegratorOptions five{IntegratorMethod::kRk4Multirate, 0.01};
  EXPECT_EQ(PlanIntegration(five, 0.001, 90000, sensors, "c").substeps, 10);
  const IntegrationPlan fixed =
      PlanIntegration({IntegratorMethod::kRk4Fixed, 0.0}, 0.001, 90000, sensors, "c");
  EXPECT_EQ(fixed.method, IntegratorMethod::kRk4Fixed);
  EXPECT_EQ(fixed.substeps, 1);
  // An odd number of steps in the run, or 200 Hz vanes at 2 ms... : the default falls back.
  EXPECT_EQ(PlanIntegration({}, 0.001, 90001, sensors, "c").method, IntegratorMethod::kRk4Fixed);
  SensorOptions odd = sensors;
  odd.airspeed.rate_hz = 200.0;  // every 5 sim steps
  EXPECT_EQ(PlanIntegration({}, 0.001, 90000, odd, "c").method, IntegratorMethod::kRk4Fixed);
  // A default step above kMaxIntegratorStepS (sim.dt_s = 0.01) falls back too.
  EXPECT_EQ(PlanIntegration({}, 0.01, 9000, SensorOptions{}, "c").method,
            IntegratorMethod::kRk4Fixed);
  // Explicit steps that cannot be: odd multiples, non-multiples, off the sensor grid.
  for (double step : {0.001, 0.003, 0.0025, 0.004}) {
    EXPECT_THROW(
        PlanIntegration({IntegratorMethod::kRk4Multirate, step}, 0.001, 90000, sensors, "c"),
        InputError)
        << step;
  }
}

class IntegratorKey : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("aerosens_integrator_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  Scenario Load(const std::string& sim) {
    const std::string cfg = std::string(AEROSENS_SOURCE_DIR) + "/configs/";
    const auto p = dir_ / "scenario.yaml";
    std::ofstream(p) << "name: t\naircraft: " << cfg
                     << "aircraft/study_flying_wing.yaml\nsensors: " << cfg
                     << "sensors/low_cost.yaml\nwind:\n  profile: {type: steady}\nsim:\n"
                     << sim;
    return LoadScenario(p);
  }
  void ExpectError(const std::string& sim, const std::string& fragment) {
    try {
      Load(sim);
      ADD_FAILURE() << "no error for:\n" << sim;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  }
  std::filesystem::path dir_;
};

TEST_F(IntegratorKey, ReadsTheMethodAndStep) {
  EXPECT_EQ(Load("  duration_s: 10\n").sim.integrator.method, IntegratorMethod::kRk4Multirate);
  EXPECT_EQ(Load("  integrator: {method: rk4_fixed}\n").sim.integrator.method,
            IntegratorMethod::kRk4Fixed);
  const Scenario s = Load("  integrator: {method: rk4_multirate, step_s: 0.01}\n");
  EXPECT_EQ(s.sim.integrator.method, IntegratorMethod::kRk4Multirate);
  EXPECT_DOUBLE_EQ(s.sim.integrator.step_s, 0.01);
}

TEST_F(IntegratorKey, RejectsBadValuesWithFileLineAndKey) {
  ExpectError("  integrator: {method: rk5}\n", "scenario.yaml:7: key 'sim.integrator.method'");
  ExpectError("  integrator: {method: rk4_fixed, step_s: 0.002}\n",
              "scenario.yaml:7: key 'sim.integrator.step_s'");
  ExpectError("  integrator: {step_s: 0.05}\n", "key 'sim.integrator.step_s'");
  ExpectError("  integrator: {order: 4}\n", "sim.integrator.order");
  ExpectError("  integrator: rk4\n", "sim.integrator");
  // 3 ms: not an even multiple of dt_s; 4 ms: the 100 Hz sensors sample between steps.
  ExpectError("  integrator:\n    step_s: 0.003\n",
              "scenario.yaml:8: key 'sim.integrator.step_s': 0.003 s is not an even multiple");
  ExpectError("  integrator:\n    step_s: 0.004\n",
              "scenario.yaml:8: key 'sim.integrator.step_s': 0.004 s does not fit the sample "
              "grid: sensors.ins.rate_hz");
}

}  // namespace
}  // namespace aerosens
