// The direct calculation (docs/method.md §8) is exact on noiseless data: a log built so that the wind
// triangle V_g = R V_b + W holds exactly, with the ground velocity linear in time so that linear
// interpolation of 10 Hz GNSS is exact at the 100 Hz INS times.
#include "core/estimation/direct.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "core/aircraft/aircraft.h"
#include "core/math/rotations.h"

namespace aerosens {
namespace {

std::string Config(const std::string& rel) {
  return std::string(AEROSENS_SOURCE_DIR) + "/configs/" + rel;
}

Vec3d TrueWind(double t) {
  return Vec3d(4.0 + 0.3 * std::sin(0.7 * t), 5.0 - 0.2 * t, -1.0 + 0.1 * std::cos(1.3 * t));
}
Vec3d GroundVelocity(double t) { return Vec3d(20.0 + 0.5 * t, 6.0 - 0.25 * t, -0.3 + 0.05 * t); }
Vec3d Euler(double t) {
  return Vec3d(0.3 + 0.05 * t, 0.04 + 0.01 * std::sin(t), 0.1 * std::sin(0.5 * t));
}

// INS, airspeed, vanes and controls at 100 Hz, GNSS at `gnss_rate_hz`, all noiseless.
FlightLog MakeLog(double gnss_rate_hz) {
  FlightLog log;
  const int n = 400;
  for (int k = 0; k < n; ++k) {
    const double t = 0.01 * k;
    const Vec3d e = Euler(t);
    const Vec3d v_air =
        RotationNedFromBody(e(0), e(1), e(2)).transpose() * (GroundVelocity(t) - TrueWind(t));
    const AirData<double> a = ComputeAirData(v_air);
    log.ins.t.push_back(t);
    log.ins.p.push_back(0.01);
    log.ins.q.push_back(0.02);
    log.ins.r.push_back(-0.01);
    log.ins.psi.push_back(e(0));
    log.ins.theta.push_back(e(1));
    log.ins.phi.push_back(e(2));
    log.ins.ax.push_back(0.0);
    log.ins.ay.push_back(0.0);
    log.ins.az.push_back(-9.8);
    log.airspeed.t.push_back(t);
    log.airspeed.v.push_back(a.airspeed);
    log.vanes.t.push_back(t);
    log.vanes.alpha.push_back(a.alpha);
    log.vanes.beta.push_back(a.beta);
    log.controls.t.push_back(t);
    log.controls.delta_a.push_back(0.0);
    log.controls.delta_e.push_back(0.02);
    log.controls.delta_p.push_back(0.4);
  }
  const int every = static_cast<int>(std::round(100.0 / gnss_rate_hz));
  for (int k = 0; k < n; k += every) {
    const double t = 0.01 * k;
    const Vec3d vg = GroundVelocity(t);
    log.gnss.t.push_back(t);
    log.gnss.vn.push_back(vg(0));
    log.gnss.ve.push_back(vg(1));
    log.gnss.vd.push_back(vg(2));
  }
  return log;
}

TEST(Direct, ExactOnNoiselessDataWithInterpolatedGnss) {
  const Aircraft ac = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
  const FlightLog log = MakeLog(10.0);
  const EstimateSeries s = RunDirect(log, ac, DirectOptions{});
  ASSERT_EQ(s.status, "ok");
  ASSERT_EQ(s.size(), log.ins.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3d w = TrueWind(s.t[i]);
    // Beyond the last GNSS sample the velocity is held, so stop at it.
    if (s.t[i] > log.gnss.t.back()) break;
    EXPECT_NEAR(s.wn[i], w(0), 1e-9) << "t " << s.t[i];
    EXPECT_NEAR(s.we[i], w(1), 1e-9) << "t " << s.t[i];
    EXPECT_NEAR(s.wd[i], w(2), 1e-9) << "t " << s.t[i];
  }
}

TEST(Direct, HeldGnssIsExactAtGnssTimesAndLagsBetween) {
  const Aircraft ac = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
  const FlightLog log = MakeLog(10.0);
  DirectOptions options;
  options.gnss_alignment = GnssAlignment::kHold;
  const EstimateSeries s = RunDirect(log, ac, options);
  ASSERT_EQ(s.status, "ok");
  double max_between = 0.0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Vec3d w = TrueWind(s.t[i]);
    const double err = std::abs(s.wn[i] - w(0));
    if (i % 10 == 0) {
      EXPECT_NEAR(err, 0.0, 1e-9) << "t " << s.t[i];
    } else {
      max_between = std::max(max_between, err);
    }
  }
  // Holding a ground velocity that grows at 0.5 m/s^2 for up to 0.09 s.
  EXPECT_NEAR(max_between, 0.045, 0.005);
}

TEST(Direct, CoefficientsComeFromTheEstimatorModelAtTheMeasuredAirData) {
  const Aircraft ac = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
  const FlightLog log = MakeLog(10.0);
  const EstimateSeries s = RunDirect(log, ac, DirectOptions{});
  const AirData<double> air{log.airspeed.v[5], log.vanes.alpha[5], log.vanes.beta[5]};
  const auto c = EvaluateCoefficients(ac, ac.params, air, Vec3d(0.01, 0.02, -0.01),
                                      Controls<double>{0.0, 0.02, 0.4});
  EXPECT_DOUBLE_EQ(s.cl[5], c.CL);
  EXPECT_DOUBLE_EQ(s.cd[5], c.CD);
  EXPECT_DOUBLE_EQ(s.alpha[5], log.vanes.alpha[5]);
}

TEST(Direct, UnavailableWithoutVanes) {
  const Aircraft ac = LoadAircraft(Config("aircraft/study_flying_wing.yaml"));
  FlightLog log = MakeLog(10.0);
  log.vanes = VaneStream{};
  const EstimateSeries s = RunDirect(log, ac, DirectOptions{});
  EXPECT_EQ(s.status, "unavailable");
  EXPECT_NE(s.reason.find("vane"), std::string::npos);
  EXPECT_EQ(s.size(), 0u);
}

}  // namespace
}  // namespace aerosens
