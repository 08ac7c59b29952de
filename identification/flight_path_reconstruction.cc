#include "identification/flight_path_reconstruction.h"

#include <ceres/jet.h>

#include <cmath>

#include "core/math/rotations.h"

namespace aerosens::identification {
namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

// Attitude propagation over dt with bias-corrected mean rate (midpoint rule).
template <typename T>
Eigen::Matrix<T, 6, 1> PropagateAttitude(const Eigen::Matrix<T, 6, 1>& x, const Vec3d& omega_mean,
                                         double dt) {
  const Vec3<T> eta = x.template head<3>();
  const Vec3<T> bias = x.template tail<3>();
  const Vec3<T> w = omega_mean.cast<T>() - bias;
  const Vec3<T> d0 = EulerRates(eta(1), eta(2), w);
  const Vec3<T> mid = eta + T(0.5 * dt) * d0;
  const Vec3<T> d1 = EulerRates(mid(1), mid(2), w);
  Eigen::Matrix<T, 6, 1> out;
  out.template head<3>() = eta + T(dt) * d1;
  out.template tail<3>() = bias;
  return out;
}

// Euler-rate matrix T(eta) as a matrix (d eta/dt = T omega).
Mat3d EulerRateMatrix(double theta, double phi) {
  Mat3d m;
  for (int i = 0; i < 3; ++i) {
    Vec3d e = Vec3d::Zero();
    e(i) = 1.0;
    m.col(i) = EulerRates(theta, phi, e);
  }
  return m;
}

struct KalmanStore {
  std::vector<Vec6> x_f, x_p;  // filtered at k; predicted at k (from k - 1)
  std::vector<Mat6> p_f, p_p;
  std::vector<Mat6> f;  // transition k -> k + 1
};

// Rauch-Tung-Striebel backward pass; `wrap_yaw` wraps the state-0 difference (yaw).
std::vector<Vec6> Smooth(const KalmanStore& s, bool wrap_yaw) {
  const std::size_t n = s.x_f.size();
  std::vector<Vec6> xs(n);
  xs[n - 1] = s.x_f[n - 1];
  for (std::size_t k = n - 1; k-- > 0;) {
    const Mat6 g = s.p_f[k] * s.f[k].transpose() * s.p_p[k + 1].inverse();
    Vec6 d = xs[k + 1] - s.x_p[k + 1];
    if (wrap_yaw) d(0) = WrapPi(d(0));
    xs[k] = s.x_f[k] + g * d;
  }
  return xs;
}

}  // namespace

ReconstructedPath ReconstructFlightPath(const InsStream& ins, const GnssStream& gnss,
                                        const ReconstructionOptions& o) {
  const std::size_t n = ins.size();
  ReconstructedPath out;
  if (n == 0) return out;

  // 1. Attitude and gyro bias.
  KalmanStore a;
  a.x_f.resize(n);
  a.x_p.resize(n);
  a.p_f.resize(n);
  a.p_p.resize(n);
  a.f.resize(n);
  const double r_att = o.attitude_sigma_rad * o.attitude_sigma_rad;
  Vec6 x = Vec6::Zero();
  x.head<3>() = Vec3d(ins.psi[0], ins.theta[0], ins.phi[0]);
  Mat6 p = Mat6::Zero();
  p.topLeftCorner<3, 3>() = Mat3d::Identity() * r_att;
  p.bottomRightCorner<3, 3>() =
      Mat3d::Identity() * o.gyro_bias_sigma_rad_s * o.gyro_bias_sigma_rad_s;
  using Jet6 = ceres::Jet<double, 6>;
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      const double dt = ins.t[k] - ins.t[k - 1];
      const Vec3d omega_mean(0.5 * (ins.p[k] + ins.p[k - 1]), 0.5 * (ins.q[k] + ins.q[k - 1]),
                             0.5 * (ins.r[k] + ins.r[k - 1]));
      Eigen::Matrix<Jet6, 6, 1> xj;
      for (int i = 0; i < 6; ++i) xj(i) = Jet6(x(i), i);
      const Eigen::Matrix<Jet6, 6, 1> yj = PropagateAttitude(xj, omega_mean, dt);
      Mat6 f;
      for (int i = 0; i < 6; ++i) {
        x(i) = yj(i).a;
        f.row(i) = yj(i).v.transpose();
      }
      const Mat3d te = EulerRateMatrix(x(1), x(2));
      Mat6 q = Mat6::Zero();
      q.topLeftCorner<3, 3>() =
          te * te.transpose() * (dt * dt * o.gyro_sigma_rad_s * o.gyro_sigma_rad_s);
      q.bottomRightCorner<3, 3>() =
          Mat3d::Identity() * (dt * o.gyro_bias_walk_rad_s * o.gyro_bias_walk_rad_s);
      p = f * p * f.transpose() + q;
      a.f[k - 1] = f;
    }
    a.x_p[k] = x;
    a.p_p[k] = p;
    // Update with the measured attitude (H = [I 0]).
    Vec3d innov(ins.psi[k] - x(0), ins.theta[k] - x(1), ins.phi[k] - x(2));
    innov(0) = WrapPi(innov(0));
    innov(2) = WrapPi(innov(2));
    const Mat3d s = p.topLeftCorner<3, 3>() + Mat3d::Identity() * r_att;
    const Eigen::Matrix<double, 6, 3> gain = p.leftCols<3>() * s.inverse();
    x += gain * innov;
    p = (Mat6::Identity() - gain * Eigen::Matrix<double, 3, 6>::Identity()) * p;
    p = 0.5 * (p + p.transpose());
    a.x_f[k] = x;
    a.p_f[k] = p;
  }
  a.f[n - 1] = Mat6::Identity();
  const std::vector<Vec6> att = Smooth(a, true);
  out.euler.resize(n);
  out.omega_body.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    out.euler[k] = att[k].head<3>();
    out.omega_body[k] = Vec3d(ins.p[k], ins.q[k], ins.r[k]) - att[k].tail<3>();
  }
  out.gyro_bias_rad_s = att[0].tail<3>();

  // 2. Ground velocity and accelerometer bias, with the smoothed attitude.
  KalmanStore v;
  v.x_f.resize(n);
  v.x_p.resize(n);
  v.p_f.resize(n);
  v.p_p.resize(n);
  v.f.resize(n);
  const double r_gnss = o.gnss_velocity_sigma_m_s * o.gnss_velocity_sigma_m_s;
  const Vec3d g_ned(0.0, 0.0, kGravity);
  std::size_t j = 0;
  while (j < gnss.size() && gnss.t[j] < ins.t[0]) ++j;
  x = Vec6::Zero();
  if (gnss.size() > 0) {
    const std::size_t i0 = j < gnss.size() ? j : gnss.size() - 1;
    x.head<3>() = Vec3d(gnss.vn[i0], gnss.ve[i0], gnss.vd[i0]);
  }
  p = Mat6::Zero();
  p.topLeftCorner<3, 3>() = Mat3d::Identity() * (r_gnss + 1.0);
  p.bottomRightCorner<3, 3>() =
      Mat3d::Identity() * o.accel_bias_sigma_m_s2 * o.accel_bias_sigma_m_s2;
  const auto rotation = [&](std::size_t k) {
    return RotationNedFromBody(out.euler[k](0), out.euler[k](1), out.euler[k](2));
  };
  const auto accel = [&](std::size_t k) { return Vec3d(ins.ax[k], ins.ay[k], ins.az[k]); };
  for (std::size_t k = 0; k < n; ++k) {
    if (k > 0) {
      const double dt = ins.t[k] - ins.t[k - 1];
      const Vec3d eta_mid = 0.5 * (out.euler[k] + out.euler[k - 1]);
      const Mat3d r_mid = RotationNedFromBody(eta_mid(0), eta_mid(1), eta_mid(2));
      const Vec3d a_mean = 0.5 * (accel(k) + accel(k - 1));
      Mat6 f = Mat6::Identity();
      f.topRightCorner<3, 3>() = -dt * r_mid;
      const Vec3d bias = x.tail<3>();
      x.head<3>() += dt * (r_mid * (a_mean - bias) + g_ned);
      Mat6 q = Mat6::Zero();
      q.topLeftCorner<3, 3>() =
          Mat3d::Identity() * (dt * dt * o.accel_sigma_m_s2 * o.accel_sigma_m_s2);
      q.bottomRightCorner<3, 3>() =
          Mat3d::Identity() * (dt * o.accel_bias_walk_m_s2 * o.accel_bias_walk_m_s2);
      p = f * p * f.transpose() + q;
      v.f[k - 1] = f;
    }
    v.x_p[k] = x;
    v.p_p[k] = p;
    const Mat3d r_k = rotation(k);
    const Vec3d a_ned = r_k * (accel(k) - x.tail<3>()) + g_ned;
    while (j < gnss.size() && gnss.t[j] <= ins.t[k]) {
      const Vec3d z = Vec3d(gnss.vn[j], gnss.ve[j], gnss.vd[j]) + (ins.t[k] - gnss.t[j]) * a_ned;
      const Vec3d innov = z - x.head<3>();
      const Mat3d s = p.topLeftCorner<3, 3>() + Mat3d::Identity() * r_gnss;
      const Eigen::Matrix<double, 6, 3> gain = p.leftCols<3>() * s.inverse();
      x += gain * innov;
      p = (Mat6::Identity() - gain * Eigen::Matrix<double, 3, 6>::Identity()) * p;
      p = 0.5 * (p + p.transpose());
      ++j;
    }
    v.x_f[k] = x;
    v.p_f[k] = p;
  }
  v.f[n - 1] = Mat6::Identity();
  const std::vector<Vec6> vel = Smooth(v, false);
  out.v_ground_ned.resize(n);
  for (std::size_t k = 0; k < n; ++k) out.v_ground_ned[k] = vel[k].head<3>();
  out.accel_bias_m_s2 = vel[0].tail<3>();
  return out;
}

}  // namespace aerosens::identification
