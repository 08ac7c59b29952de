// The filter step of issue #15 (plain covariance form P - b b^T per row, symmetric by construction,
// the identity rows of rates and attitude as columns of P, the symmetric half of F P F^T) against
// the step it replaced, kept in reference_ekf.h (Joseph form, dense F P F^T, symmetrised after each
// step). Both run over the 90 s steady flight (configs/scenarios/steady.yaml, seed 1) with the
// inputs aligned as RunEkf aligns them, and must agree at every one of the 9,000 steps:
//   state:       |x - x_ref| <= 1e-9 (1 + |x_ref|) per component (wind: 6e-9 m/s at 5 m/s);
//   covariance:  |P_ii - P_ref,ii| <= 1e-9 P_ref,ii, and every P_ij within
//                1e-9 sqrt(P_ref,ii P_ref,jj);
//   NIS:         within 1e-8 (1 + NIS_ref) for every sensor fused at the step.
// The measured differences are about five orders of magnitude below these (largest difference /
// tolerance 2e-6 to 2e-5, docs/performance.md, "21 December 2026"); an update that drops a term
// (checked once by hand: the last term of the second half of F P F^T, or the wind-coupled cross
// terms of Q) misses them by factors of 1e7 to 1e9. The new covariance must also be
// exactly symmetric after every step, since the filter no longer symmetrises it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>

#include "core/estimation/ekf.h"
#include "core/estimation/estimator_options.h"
#include "core/estimation/run_estimators.h"
#include "core/sim/scenario.h"
#include "core/sim/simulator.h"
#include "tests/core/estimation/reference_ekf.h"

namespace aerosens {
namespace {

constexpr double kStateTolerance = 1e-9;       // relative to 1 + |x|
constexpr double kCovarianceTolerance = 1e-9;  // relative to sqrt(P_ii P_jj)
constexpr double kNisTolerance = 1e-8;         // relative to 1 + NIS
constexpr double kTimeTolerance_s = 1e-9;      // as in RunEkf

std::string Config(const std::string& rel) {
  return std::string(AEROSENS_SOURCE_DIR) + "/configs/" + rel;
}

struct Flight {
  Scenario scenario;
  FlightLog log;
  EstimatorOptions options;
  double rho = 1.225;
};

const Flight& SteadyFlight() {
  static const Flight f = [] {
    Flight out;
    out.scenario = LoadScenario(Config("scenarios/steady.yaml"));
    out.log = Simulate(out.scenario, 1);
    if (!out.scenario.estimator_config.empty())
      out.options = LoadEstimatorOptions(out.scenario.estimator_config);
    out.rho = EstimatorAirDensity(out.log, out.options.ekf);
    return out;
  }();
  return f;
}

// Largest differences over the run, as fractions of the tolerances above.
struct Agreement {
  double state = 0.0;
  double covariance = 0.0;
  double nis = 0.0;
  std::size_t steps = 0;
  bool symmetric = true;
};

// Runs both filters over the flight, step by step as RunEkf does (controls held at the latest
// sample, airspeed and GNSS samples fused at the first INS step at or after their time), starting
// from the truth at the first INS sample.
template <int K>
Agreement Compare(const Flight& f, const EkfOptions& options, const OffsetOptions& offsets) {
  using StateVec = StateVectorOf<K>;
  EkfModelConstants constants(f.scenario.truth_aircraft, f.rho);
  EkfT<K> ekf(constants, options, offsets);
  constants.offsets = OffsetLayout::Of(offsets);
  StateVec q, sigma0;
  q.template head<State::kSize>() << options.q_air_velocity_m_s2, options.q_rate_rad_s2,
      options.q_attitude_rad_s, options.q_wind_m_s2;
  sigma0.template head<State::kSize>() << options.p0_air_velocity_m_s, options.p0_rate_rad_s,
      options.p0_attitude_rad, options.p0_wind_m_s;
  if constexpr (K > 0) {
    int k = 0;
    for (const OffsetCoefficientOptions& c : offsets.coefficients) {
      if (!offsets.enabled || !c.estimated) continue;
      q(State::kOffset + k) = c.process_noise_per_sqrt_s;
      sigma0(State::kOffset + k) = c.initial_sigma;
      ++k;
    }
  }
  testing::ReferenceEkf<K> ref(constants, options, q, sigma0);

  const FlightLog& log = f.log;
  const InsStream& ins = log.ins;
  const TruthStream& tr = log.truth;
  StateVec x0 = StateVec::Zero();
  x0.template head<State::kSize>() << tr.u[0], tr.v[0], tr.w[0], tr.p[0], tr.q[0], tr.r[0],
      tr.psi[0], tr.theta[0], tr.phi[0], tr.wn[0], tr.we[0], tr.wd[0];
  ekf.Initialize(x0);
  ref.Initialize(x0);

  std::size_t ic = 0, ia = 0, ig = 0;
  const auto controls_at = [&](double t) {
    while (ic < log.controls.size() && log.controls.t[ic] <= t + kTimeTolerance_s) ++ic;
    const std::size_t c = ic == 0 ? 0 : ic - 1;
    return Controls<double>{log.controls.delta_a[c], log.controls.delta_e[c],
                            log.controls.delta_p[c]};
  };
  for (; ia < log.airspeed.size() && log.airspeed.t[ia] <= ins.t[0] + kTimeTolerance_s; ++ia) {
  }
  for (; ig < log.gnss.size() && log.gnss.t[ig] <= ins.t[0] + kTimeTolerance_s; ++ig) {
  }
  Controls<double> u_prev = controls_at(ins.t[0]);
  Agreement worst;
  for (std::size_t i = 1; i < ins.size(); ++i) {
    const double t = ins.t[i];
    const double dt = t - ins.t[i - 1];
    const Controls<double> u = controls_at(t);
    const Vec3d rates(ins.p[i], ins.q[i], ins.r[i]);
    const Vec3d euler(ins.psi[i], ins.theta[i], ins.phi[i]);
    ekf.Predict(dt, u_prev);
    ref.Predict(dt, u_prev);
    ekf.BeginUpdate(u);
    ref.BeginUpdate(u);
    ekf.FuseRates(rates);
    ref.FuseRates(rates);
    ekf.FuseAttitude(euler);
    ref.FuseAttitude(euler);
    for (; ia < log.airspeed.size() && log.airspeed.t[ia] <= t + kTimeTolerance_s; ++ia) {
      ekf.FuseAirspeed(log.airspeed.v[ia]);
      ref.FuseAirspeed(log.airspeed.v[ia]);
    }
    for (; ig < log.gnss.size() && log.gnss.t[ig] <= t + kTimeTolerance_s; ++ig) {
      const Vec3d v(log.gnss.vn[ig], log.gnss.ve[ig], log.gnss.vd[ig]);
      ekf.FuseGnss(v);
      ref.FuseGnss(v);
    }
    const Vec3d a(ins.ax[i], ins.ay[i], ins.az[i]);
    ekf.FuseAccelerometer(a);
    ref.FuseAccelerometer(a);
    EXPECT_TRUE(ekf.EndStep()) << ekf.reason();
    ref.EndStep();
    if (ekf.diverged()) break;
    u_prev = u;
    ++worst.steps;

    const auto& x = ekf.x();
    const auto& p = ekf.P();
    const auto& x_ref = ref.x();
    const auto& p_ref = ref.P();
    for (int r = 0; r < EkfT<K>::kSize; ++r) {
      double dx = std::abs(x(r) - x_ref(r));
      if (r == State::kPsi) dx = std::abs(WrapPi(x(r) - x_ref(r)));
      worst.state = std::max(worst.state, dx / (kStateTolerance * (1.0 + std::abs(x_ref(r)))));
      for (int c = 0; c < EkfT<K>::kSize; ++c) {
        const double scale = std::sqrt(p_ref(r, r) * p_ref(c, c));
        worst.covariance = std::max(
            worst.covariance, std::abs(p(r, c) - p_ref(r, c)) / (kCovarianceTolerance * scale));
        if (p(r, c) != p(c, r)) worst.symmetric = false;
      }
    }
    for (int s = 0; s < kNumEkfSensors; ++s) {
      const double nis = ekf.step_nis(static_cast<EkfSensor>(s));
      const double nis_ref = ref.step_nis(static_cast<EkfSensor>(s));
      EXPECT_EQ(std::isnan(nis), std::isnan(nis_ref)) << "sensor " << s << " at step " << i;
      if (std::isnan(nis) || std::isnan(nis_ref)) continue;
      worst.nis = std::max(worst.nis,
                           std::abs(nis - nis_ref) / (kNisTolerance * (1.0 + std::abs(nis_ref))));
    }
  }
  return worst;
}

void ExpectAgreement(const Agreement& a, std::size_t expected_steps) {
  EXPECT_EQ(a.steps, expected_steps);
  // Each figure is the largest difference of the run divided by its tolerance.
  EXPECT_LE(a.state, 1.0);
  EXPECT_LE(a.covariance, 1.0);
  EXPECT_LE(a.nis, 1.0);
  EXPECT_TRUE(a.symmetric) << "P is not exactly symmetric after some step";
  std::printf(
      "largest difference / tolerance over %zu steps: state %.3g, covariance %.3g, NIS %.3g\n",
      a.steps, a.state, a.covariance, a.nis);
}

TEST(EkfReformulation, PlainFilterMatchesTheJosephFormStepOver90s) {
  const Flight& f = SteadyFlight();
  ASSERT_EQ(f.log.ins.size(), 9001u);
  ASSERT_EQ(f.log.truth.size(), f.log.ins.size());
  ExpectAgreement(Compare<0>(f, f.options.ekf, Ekf::NoOffsets()), 9000u);
}

TEST(EkfReformulation, OffsetsFilterMatchesTheJosephFormStepOver90s) {
  const Flight& f = SteadyFlight();
  OffsetOptions offsets;  // CL0 and CD0
  // The reference integrates the state by forward Euler in each covariance step.
  offsets.state_integration = OffsetOptions::StateIntegration::kEuler;
  EkfOptions options = f.options.ekf;
  options.max_prediction_step_s = offsets.max_prediction_step_s;  // 5 ms steps of both
  ExpectAgreement(Compare<2>(f, options, offsets), 9000u);
}

}  // namespace
}  // namespace aerosens
