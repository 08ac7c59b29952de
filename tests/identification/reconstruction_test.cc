// Flight-path reconstruction on kinematically consistent synthetic data: Euler angles integrated
// finely from prescribed body rates, ground velocity prescribed analytically, specific force
// a = R_body_ned (dV/dt - [0, 0, g]); sensors sampled with noise and constant biases. The smoothed
// attitude and velocity must be several times more accurate than the raw measurements, and the
// biases recovered.
#include <gtest/gtest.h>

#include <cmath>

#include "core/math/random.h"
#include "core/math/rotations.h"
#include "identification/flight_path_reconstruction.h"

namespace aerosens::identification {
namespace {

Vec3d Omega(double t) {
  return Vec3d(0.3 * std::sin(0.9 * t), 0.15 * std::sin(1.4 * t + 0.3),
               0.12 + 0.05 * std::sin(0.5 * t));
}
Vec3d GroundVelocity(double t) {
  return Vec3d(15.0 * std::cos(0.12 * t), 15.0 * std::sin(0.12 * t), 0.8 * std::sin(0.7 * t));
}
Vec3d GroundAcceleration(double t) {
  return Vec3d(-1.8 * std::sin(0.12 * t), 1.8 * std::cos(0.12 * t), 0.56 * std::cos(0.7 * t));
}

struct Truth {
  std::vector<double> t;
  std::vector<Vec3d> euler, v;
};

TEST(FlightPathReconstruction, SmoothsAttitudeAndVelocityAndFindsBiases) {
  const double dt = 0.01, fine = 0.001;
  const int n = 6000;
  const Vec3d gyro_bias(0.004, -0.006, 0.003);  // rad/s
  const Vec3d accel_bias(0.05, -0.04, 0.10);    // m/s^2
  const double att_sigma = 1.0 * kDegToRad, gyro_sigma = 0.5 * kDegToRad, accel_sigma = 0.1,
               gnss_sigma = 0.3;
  Rng rng(7, "reconstruction");
  InsStream ins;
  GnssStream gnss;
  Truth truth;
  Vec3d eta(0.2, 0.05, 0.0);
  double t = 0.0;
  for (int k = 0; k < n; ++k) {
    t = k * dt;
    const Mat3d r = RotationNedFromBody(eta(0), eta(1), eta(2));
    const Vec3d a_body = r.transpose() * (GroundAcceleration(t) - Vec3d(0.0, 0.0, kGravity));
    const Vec3d w = Omega(t);
    ins.t.push_back(t);
    ins.p.push_back(w(0) + gyro_bias(0) + gyro_sigma * rng.Gaussian());
    ins.q.push_back(w(1) + gyro_bias(1) + gyro_sigma * rng.Gaussian());
    ins.r.push_back(w(2) + gyro_bias(2) + gyro_sigma * rng.Gaussian());
    ins.psi.push_back(WrapPi(eta(0) + att_sigma * rng.Gaussian()));
    ins.theta.push_back(eta(1) + att_sigma * rng.Gaussian());
    ins.phi.push_back(eta(2) + att_sigma * rng.Gaussian());
    ins.ax.push_back(a_body(0) + accel_bias(0) + accel_sigma * rng.Gaussian());
    ins.ay.push_back(a_body(1) + accel_bias(1) + accel_sigma * rng.Gaussian());
    ins.az.push_back(a_body(2) + accel_bias(2) + accel_sigma * rng.Gaussian());
    if (k % 10 == 0) {
      const Vec3d v = GroundVelocity(t);
      gnss.t.push_back(t);
      gnss.vn.push_back(v(0) + gnss_sigma * rng.Gaussian());
      gnss.ve.push_back(v(1) + gnss_sigma * rng.Gaussian());
      gnss.vd.push_back(v(2) + gnss_sigma * rng.Gaussian());
    }
    truth.t.push_back(t);
    truth.euler.push_back(eta);
    truth.v.push_back(GroundVelocity(t));
    // RK4 of the Euler kinematics to the next epoch.
    for (int s = 0; s < 10; ++s) {
      const double ts = t + s * fine;
      const auto f = [&](const Vec3d& e, double tt) { return EulerRates(e(1), e(2), Omega(tt)); };
      const Vec3d k1 = f(eta, ts), k2 = f(eta + 0.5 * fine * k1, ts + 0.5 * fine),
                  k3 = f(eta + 0.5 * fine * k2, ts + 0.5 * fine),
                  k4 = f(eta + fine * k3, ts + fine);
      eta += fine / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
    }
  }
  ReconstructionOptions o;
  const ReconstructedPath path = ReconstructFlightPath(ins, gnss, o);
  ASSERT_EQ(path.euler.size(), ins.size());
  double att_raw = 0.0, att_smooth = 0.0, v_raw = 0.0, v_smooth = 0.0;
  int count = 0, gnss_count = 0;
  for (int k = 500; k < n - 500; ++k) {  // away from the ends
    const auto kk = static_cast<std::size_t>(k);
    const Vec3d raw(ins.psi[kk], ins.theta[kk], ins.phi[kk]);
    for (int i = 0; i < 3; ++i) {
      att_raw += std::pow(WrapPi(raw(i) - truth.euler[kk](i)), 2);
      att_smooth += std::pow(WrapPi(path.euler[kk](i) - truth.euler[kk](i)), 2);
    }
    v_smooth += (path.v_ground_ned[kk] - truth.v[kk]).squaredNorm();
    ++count;
    if (k % 10 == 0) {
      const std::size_t g = kk / 10;
      v_raw += (Vec3d(gnss.vn[g], gnss.ve[g], gnss.vd[g]) - truth.v[kk]).squaredNorm();
      ++gnss_count;
    }
  }
  att_raw = std::sqrt(att_raw / (3 * count));
  att_smooth = std::sqrt(att_smooth / (3 * count));
  v_raw = std::sqrt(v_raw / (3 * gnss_count));
  v_smooth = std::sqrt(v_smooth / (3 * count));
  EXPECT_NEAR(att_raw, att_sigma, 0.05 * att_sigma);
  EXPECT_LT(att_smooth, att_raw / 5.0)
      << "smoothed attitude rms " << att_smooth * kRadToDeg << " deg";
  EXPECT_NEAR(v_raw, gnss_sigma, 0.1 * gnss_sigma);
  EXPECT_LT(v_smooth, v_raw / 4.0) << "smoothed velocity rms " << v_smooth << " m/s";
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(path.gyro_bias_rad_s(i), gyro_bias(i), 0.001) << i;
    EXPECT_NEAR(path.accel_bias_m_s2(i), accel_bias(i), 0.03) << i;
  }
  // The output rates are the gyro rates minus the smoothed bias.
  EXPECT_NEAR(path.omega_body[0](1), ins.q[0] - path.gyro_bias_rad_s(1), 1e-12);
}

}  // namespace
}  // namespace aerosens::identification
