// The aerodynamic-model extended Kalman filter of docs/method.md §6 (state, observations and frames in
// core/estimation/ekf_model.h), with K offset states (EkfT<K>; Ekf = EkfT<0> is the plain filter).
// The offsets are random walks (d offset/dt = 0, Q = q^2 dt) that enter the model's coefficients;
// their columns of F and of the accelerometer rows are the only additions, so EkfT<0> runs exactly
// the operations of the plain filter. Instantiated for K = 0..5 (kNumOffsetCoefficients).
//
// One filter step at INS time t_k:
//   Predict(dt, u_{k-1}):  x^- = x + dt f(x, u),  P^- = F P F^T + Q,  F = I + dt df/dx  (forward
//                          Euler, sub-stepped when dt exceeds max_prediction_step_s; the offsets
//                          filter integrates x over each covariance step by the Taylor series
//                          x + h f + h^2/2 A f + h^3/6 A^2 f with A = df/dx, or with
//                          offsets.state_integration: euler in sub-steps of
//                          offsets.max_prediction_step_s)
//   BeginUpdate(u_k):      fixes the linearisation point x^- of this step's observations
//                          (docs/method.md §6: h and H = dh/dx are evaluated at x^-)
//   Fuse*(...):            the rows of each sensor that has a new sample. Rows are processed one at
//                          a time (R is diagonal), each with the innovation z_j - h_j(x^-) - H_j (x
//                          - x^-), which is algebraically the batch update K = P H^T (H P H^T +
//                          R)^-1; the yaw innovation is wrapped to (-pi, pi]; non-finite
//                          measurement values are skipped and counted. The covariance update of a
//                          row is P = (I - K h) P = P - b b^T with b = P h^T / sqrt(h P h^T + r),
//                          which updates P_ij and P_ji with the same product and so keeps P
//                          exactly symmetric; the rows of rates and attitude (h = e_i) take P h^T
//                          as a column of P and write P once per sensor (as once per row), their
//                          innovation variances from the L D L^T factorisation of the sensor's
//                          3x3 block of P + R; the accelerometer's rows likewise, from P H^T and
//                          H P H^T + R of the covariance before the sensor (equal to row by row up
//                          to rounding).
//   EndStep():             wraps psi and checks health: a non-finite state or covariance, a
//                          non-positive variance or innovation variance, or a pivot of P's
//                          L D L^T factorisation that is not positive (every
//                          pd_check_interval_steps) sets the status to
//                          diverged with a reason. After divergence every call is a no-op.
// Predict keeps P exactly symmetric too (it computes the upper triangle of the dynamic block and
// mirrors it), so P is never symmetrised.
// No call allocates memory (fixed-size Eigen only); the reason string is built once, on divergence.
// The normalised innovation squared (NIS) of a sensor group is the sum of y_j^2 / s_j over its
// rows: the group's y^T S^-1 y given the groups fused before it in the same step (for the first
// group its marginal NIS; the sum over all groups of a step is the full y^T S^-1 y). For a
// consistent filter its mean is the number of rows of the group.
#pragma once

#include <array>
#include <cstdint>
#include <string>

#include "core/estimation/covariance_kernels.h"
#include "core/estimation/ekf_model.h"
#include "core/estimation/estimator_options.h"

namespace aerosens {

enum class EkfSensor : int { kGnss = 0, kAirspeed, kRates, kAttitude, kAccel, kCount };
inline constexpr int kNumEkfSensors = static_cast<int>(EkfSensor::kCount);
// "gnss", "airspeed", "rates", "attitude", "accel".
const char* EkfSensorName(EkfSensor sensor);

template <int K>
class EkfT {
 public:
  static constexpr int kSize = State::kSize + K;
  using StateVec = StateVectorOf<K>;
  using StateMat = StateMatrixOf<K>;

  // `offsets` must estimate K coefficients (offsets.Count() == K; std::invalid_argument otherwise);
  // its noise and prior sigmas give the offsets' Q and P0.
  EkfT(const EkfModelConstants& constants, const EkfOptions& options,
       const OffsetOptions& offsets = NoOffsets());

  // Sets x and P = P0 (from the options) and clears the status.
  void Initialize(const StateVec& x0);
  // Replaces P by (p + p^T) / 2 (to restart from a saved filter; checked by the next EndStep). The
  // filter relies on P being exactly symmetric.
  void SetCovariance(const StateMat& p) { p_ = 0.5 * (p + p.transpose()); }

  // Runs the covariance kernels of `isa` from now on (constructed with covariance::ActiveIsa());
  // std::invalid_argument when the processor cannot run it. Either build gives the same numbers.
  void UseIsa(covariance::Isa isa);
  covariance::Isa isa() const { return isa_; }

  void Predict(double dt_s, const Controls<double>& u);
  void BeginUpdate(const Controls<double>& u);
  void FuseRates(const Vec3d& rates_rad_s);
  void FuseAttitude(const Vec3d& euler_rad);  // [psi, theta, phi]
  void FuseAccelerometer(const Vec3d& specific_force_m_s2);
  void FuseAirspeed(double airspeed_m_s);
  void FuseGnss(const Vec3d& v_ned_m_s);
  // Returns false when the filter has diverged.
  bool EndStep();

  const StateVec& x() const { return x_; }
  const StateMat& P() const { return p_; }
  const EkfModelT<K>& model() const { return model_; }
  bool diverged() const { return diverged_; }
  const std::string& reason() const { return reason_; }

  // Aerodynamics at the state and controls that the last Predict started from (the posterior of the
  // previous step), for logging alpha, C_L, C_D without another model evaluation.
  const ForcesMoments<double>& last_prediction_aero() const { return prediction_aero_.fm; }
  // NIS of each sensor in the current step (NaN when the sensor was not fused), and the number of
  // rows behind it.
  double step_nis(EkfSensor s) const { return step_nis_[static_cast<int>(s)]; }
  int step_nis_rows(EkfSensor s) const { return step_rows_[static_cast<int>(s)]; }
  // Measurement rows skipped because the value was not finite, per sensor, since Initialize.
  std::int64_t skipped_rows(EkfSensor s) const { return skipped_rows_[static_cast<int>(s)]; }

  static OffsetOptions NoOffsets() {
    OffsetOptions o;
    o.enabled = false;
    return o;
  }

 private:
  // One scalar update with a row h that is non-zero only at columns idx. Returns y^2 / s, or NaN
  // after declaring divergence when s is not positive.
  template <int N>
  double ScalarUpdate(const std::array<int, N>& idx, const Eigen::Matrix<double, N, 1>& h, double y,
                      double r);
  // The three rows h = e_{first + j} of the rates or the attitude (measurements z, variances r; the
  // first innovation wrapped to (-pi, pi] when wrap_first), with their NIS and skipped rows.
  void FuseIdentityRows(EkfSensor sensor, int first, const Vec3d& z, const Vec3d& r,
                        bool wrap_first);
  // The update of x and P by one row with a = P h^T, innovation variance s = h a + r and innovation
  // y; returns y^2 / s, or NaN after declaring divergence when s is not positive or y not finite.
  double FuseRow(const StateVec& a, double s, double y);
  void AddNis(EkfSensor s, double nis);
  void Diverge(const char* what);

  EkfModelT<K> model_;
  EkfOptions options_;
  StateVec q_density2_;                            // q^2 per state
  StateVec p0_sigma_;                              // initial 1-sigma per state
  Vec3d r_gnss_, r_rates_, r_attitude_, r_accel_;  // sigma^2
  double r_airspeed_ = 1.0;
  // The offsets filter's Taylor-series state step (K > 0 and offsets.state_integration taylor).
  bool taylor_;
  // Longest Euler step of the state within a covariance step: offsets.max_prediction_step_s for the
  // offsets filter with state_integration euler, else max_prediction_step_s (one sub-step).
  double state_step_s_;
  // The covariance kernels of build isa_ (covariance::ActiveIsa() at construction, or UseIsa).
  covariance::Isa isa_;
  const covariance::Kernels<kSize>* kernels_;

  StateVec x_ = StateVec::Zero();
  StateMat p_ = StateMat::Identity();

  // Linearisation point x^- and controls of the current update (BeginUpdate).
  StateVec x_lin_ = StateVec::Zero();
  Controls<double> update_controls_;
  AeroLinearization update_aero_;
  AeroLinearization prediction_aero_;

  std::array<double, kNumEkfSensors> step_nis_{};
  std::array<int, kNumEkfSensors> step_rows_{};
  std::array<std::int64_t, kNumEkfSensors> skipped_rows_{};
  std::int64_t steps_ = 0;
  bool diverged_ = false;
  std::string reason_;
};

using Ekf = EkfT<0>;

extern template class EkfT<0>;
extern template class EkfT<1>;
extern template class EkfT<2>;
extern template class EkfT<3>;
extern template class EkfT<4>;
extern template class EkfT<5>;

}  // namespace aerosens
