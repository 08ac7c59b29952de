// The EKF step as it was formulated before issue #15 (core/estimation/ekf.cc up to December 2026),
// kept here only as the reference that the faster step is compared with (ekf_reformulation_test.cc):
//   Predict:  x^- = x + h f(x, u), P^- = F P F^T + Q with the dense (12 + K)-square F of
//             EkfModelT::EulerStep, sub-stepped like EkfT, and the wind-coupled Q;
//   Fuse*:    the same innovations, one scalar row at a time, each with the Joseph form
//             P = (I - K h) P (I - K h)^T + r K K^T, expanded to the rank-2 update
//             P - K a^T - (a - s K) K^T (a = P h^T, s = h a + r, K = a / s, 12 divisions);
//   EndStep:  P = (P + P^T) / 2 and the yaw wrap.
// No health checks beyond what the comparison needs (the test asserts that neither filter
// diverges).
#pragma once

#include <array>
#include <cmath>
#include <limits>

#include "core/estimation/ekf.h"
#include "core/estimation/ekf_model.h"
#include "core/estimation/estimator_options.h"

namespace aerosens::testing {

template <int K>
class ReferenceEkf {
 public:
  static constexpr int kSize = State::kSize + K;
  using StateVec = StateVectorOf<K>;
  using StateMat = StateMatrixOf<K>;

  // `q_density` and `p0_sigma`: the process noise per sqrt(s) and the initial sigma of every state.
  ReferenceEkf(const EkfModelConstants& constants, const EkfOptions& options,
               const StateVec& q_density, const StateVec& p0_sigma)
      : model_(constants),
        options_(options),
        q2_(q_density.cwiseProduct(q_density)),
        p0_(p0_sigma.cwiseProduct(p0_sigma).asDiagonal()) {}

  void Initialize(const StateVec& x0) {
    x_ = x0;
    p_ = p0_;
  }

  void Predict(double dt_s, const Controls<double>& u) {
    const int n = dt_s <= options_.max_prediction_step_s
                      ? 1
                      : static_cast<int>(std::ceil(dt_s / options_.max_prediction_step_s));
    const double h = dt_s / n;
    for (int step = 0; step < n; ++step) {
      StateVec x_next;
      StateMat f;
      model_.EulerStep(x_, u, h, &x_next, &f);
      const EulerTrig trig = EulerTrig::Of(x_(State::kPsi), x_(State::kTheta), x_(State::kPhi));
      x_ = x_next;
      const StateMat fp = f * p_;
      p_ = fp * f.transpose();
      p_.diagonal() += h * q2_;
      if (options_.wind_couples_air_velocity) {
        const Mat3d r = trig.RotationNedFromBody();
        const Vec3d sigma = h * q2_.template segment<3>(State::kWindN);
        const Mat3d rt_sigma = r.transpose() * sigma.asDiagonal();
        p_.template block<3, 3>(State::kU, State::kU) += rt_sigma * r;
        p_.template block<3, 3>(State::kU, State::kWindN) -= rt_sigma;
        p_.template block<3, 3>(State::kWindN, State::kU) -= rt_sigma.transpose();
      }
    }
  }

  void BeginUpdate(const Controls<double>& u) {
    x_lin_ = x_;
    u_ = u;
    nis_.fill(std::numeric_limits<double>::quiet_NaN());
  }

  void FuseRates(const Vec3d& z) {
    for (int j = 0; j < 3; ++j) {
      const int i = State::kP + j;
      Add(EkfSensor::kRates, ScalarUpdate<1>({i}, Eigen::Matrix<double, 1, 1>(1.0), z(j) - x_(i),
                                             Sq(options_.sigma_rate_rad_s(j))));
    }
  }

  void FuseAttitude(const Vec3d& z) {
    for (int j = 0; j < 3; ++j) {
      const int i = State::kPsi + j;
      double y = z(j) - x_(i);
      if (i == State::kPsi) y = WrapPi(y);
      Add(EkfSensor::kAttitude, ScalarUpdate<1>({i}, Eigen::Matrix<double, 1, 1>(1.0), y,
                                                Sq(options_.sigma_attitude_rad(j))));
    }
  }

  void FuseAirspeed(double z) {
    const Vec3d v_lin = x_lin_.template head<3>();
    const double v0 = v_lin.norm();
    const Vec3d h = v_lin / v0;
    const double y = z - v0 - h.dot((x_ - x_lin_).template head<3>());
    Add(EkfSensor::kAirspeed,
        ScalarUpdate<3>({State::kU, State::kV, State::kW}, h, y, Sq(options_.sigma_airspeed_m_s)));
  }

  void FuseGnss(const Vec3d& z) {
    const EulerTrig trig =
        EulerTrig::Of(x_lin_(State::kPsi), x_lin_(State::kTheta), x_lin_(State::kPhi));
    Vec3d v0;
    Mat3d h_v, h_e;
    EkfModelT<K>::GnssVelocity(x_lin_, trig, &v0, &h_v, &h_e);
    for (int j = 0; j < 3; ++j) {
      const StateVec dx = x_ - x_lin_;
      const double y = z(j) - v0(j) - h_v.row(j).dot(dx.template segment<3>(State::kU)) -
                       h_e.row(j).dot(dx.template segment<3>(State::kPsi)) - dx(State::kWindN + j);
      Eigen::Matrix<double, 7, 1> h;
      h << h_v.row(j).transpose(), h_e.row(j).transpose(), 1.0;
      const std::array<int, 7> idx = {State::kU,     State::kV,   State::kW,        State::kPsi,
                                      State::kTheta, State::kPhi, State::kWindN + j};
      Add(EkfSensor::kGnss, ScalarUpdate<7>(idx, h, y, Sq(options_.sigma_gnss_velocity_m_s(j))));
    }
  }

  void FuseAccelerometer(const Vec3d& z) {
    Vec3d a0;
    Mat36 h;
    typename EkfModelT<K>::AccelOffsetColumns h_offsets;
    AeroLinearization aero;
    model_.Accelerometer(x_lin_, u_, &a0, &h, &aero, &h_offsets);
    std::array<int, 6 + K> idx{};
    for (int i = 0; i < 6; ++i) idx[static_cast<std::size_t>(i)] = State::kU + i;
    for (int i = 0; i < K; ++i) idx[static_cast<std::size_t>(6 + i)] = State::kOffset + i;
    for (int j = 0; j < 3; ++j) {
      const StateVec dx = x_ - x_lin_;
      double y = z(j) - a0(j) - h.row(j).dot(dx.template head<6>());
      Eigen::Matrix<double, 6 + K, 1> h_row;
      if constexpr (K == 0) {
        h_row = h.row(j).transpose();
      } else {
        y -= h_offsets.row(j).dot(dx.template tail<K>());
        h_row << h.row(j).transpose(), h_offsets.row(j).transpose();
      }
      Add(EkfSensor::kAccel, ScalarUpdate<6 + K>(idx, h_row, y, Sq(options_.sigma_accel_m_s2(j))));
    }
  }

  void EndStep() {
    const StateMat p_transposed = p_.transpose();
    p_ = 0.5 * (p_ + p_transposed);
    x_(State::kPsi) = WrapPi(x_(State::kPsi));
  }

  const StateVec& x() const { return x_; }
  const StateMat& P() const { return p_; }
  // The step's NIS of a sensor (sum of y^2 / s over its rows; NaN when not fused).
  double step_nis(EkfSensor s) const { return nis_[static_cast<std::size_t>(s)]; }

 private:
  static double Sq(double v) { return v * v; }

  void Add(EkfSensor s, double nis) {
    double& sum = nis_[static_cast<std::size_t>(s)];
    sum = std::isnan(sum) ? nis : sum + nis;
  }

  // The pre-#15 ScalarUpdate, unchanged: Joseph form as a rank-2 update of the whole P.
  template <int N>
  double ScalarUpdate(const std::array<int, N>& idx, const Eigen::Matrix<double, N, 1>& h, double y,
                      double r) {
    StateVec a = p_.col(idx[0]) * h(0);
    for (int k = 1; k < N; ++k) a += p_.col(idx[k]) * h(k);
    double hph = 0.0;
    for (int k = 0; k < N; ++k) hph += h(k) * a(idx[k]);
    const double s = hph + r;
    const StateVec gain = a / s;
    x_ += gain * y;
    const StateVec c = a - s * gain;
    for (int j = 0; j < kSize; ++j) p_.col(j) -= gain * a(j) + c * gain(j);
    return y * y / s;
  }

  EkfModelT<K> model_;
  EkfOptions options_;
  StateVec q2_;
  StateMat p0_;
  StateVec x_ = StateVec::Zero();
  StateMat p_ = StateMat::Identity();
  StateVec x_lin_ = StateVec::Zero();
  Controls<double> u_;
  std::array<double, kNumEkfSensors> nis_{};
};

}  // namespace aerosens::testing
