// Process and observation models of the aerodynamic-model EKF (docs/method.md §6) with exact Jacobians.
//
// State x (12 + K):  [u, v, w]     m/s    air-relative velocity, body axes
//                [p, q, r]     rad/s  body rates
//                [psi, theta, phi]  rad  3-2-1 Euler angles (body to NED)
//                [wn, we, wd]  m/s    wind, NED (constant between steps: dW/dt = 0)
//                [d_1 .. d_K]  -      additive offsets of K coefficients of the estimator's model
//                              (OffsetLayout; constant between steps: dd/dt = 0). K = 0 is the
//                              plain filter; the offsets filter has K = 1..5.
// Controls u:    delta_a, delta_e (rad), delta_p (0..1), held over a step.
// Observation z (13): [Vn, Ve, Vd] = R_ned_body V_b + W (GNSS), [p, q, r] and [psi, theta, phi]
// (INS),
//                [ax, ay, az] = (F_thrust + R_body_wind F_aero) / m (accelerometer specific force
//                predicted by the aerodynamic model), V = |V_b| (airspeed).
// The offsets enter only through the model's coefficients (coefficient c_i + d_i wherever the model
// uses c_i), hence through the forces and moments of the process model and the accelerometer rows.
//
// ProcessDerivative and Observation below are the definition: they call the shared,
// scalar-templated model of core/aircraft/aero_model.h and core/dynamics/equations_of_motion.h (the
// simulator's own equations), so with T = ceres::Jet they give exact Jacobians for tests.
// EkfModelT<K> is the fast path used per filter step: the same model functions for the values
// (double), hand-derived Jacobians, the trigonometry of each evaluation point computed once, and
// only the non-zero blocks filled. Tests check its values against the templated definition and its
// Jacobians against central finite differences and jets (tests/core/estimation/ekf_model_test.cc).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <stdexcept>

#include "core/aircraft/aero_model.h"
#include "core/aircraft/aircraft.h"
#include "core/dynamics/equations_of_motion.h"
#include "core/estimation/estimator_options.h"
#include "core/math/rotations.h"
#include "core/math/types.h"

namespace aerosens {

// Named indices of the EKF state.
struct State {
  enum Index : int {
    kU = 0,
    kV,
    kW,
    kP,
    kQ,
    kR,
    kPsi,
    kTheta,
    kPhi,
    kWindN,
    kWindE,
    kWindD,
    kSize
  };
  static constexpr int kAirVelocity = kU;  // start of the 3-vector blocks
  static constexpr int kRates = kP;
  static constexpr int kEuler = kPsi;
  static constexpr int kWind = kWindN;
  // Number of leading states that the dynamics f depends on or changes (all but the wind and the
  // offsets).
  static constexpr int kDynamic = kWindN;
  // The offset states follow the wind: offset i is state kOffset + i.
  static constexpr int kOffset = kSize;
};

// Named indices of the observation vector.
struct Obs {
  enum Index : int {
    kVn = 0,
    kVe,
    kVd,
    kP,
    kQ,
    kR,
    kPsi,
    kTheta,
    kPhi,
    kAx,
    kAy,
    kAz,
    kAirspeed,
    kSize
  };
};

// State vectors and matrices of the filter with K offset states (K = 0: the plain filter).
template <int K>
using StateVectorOf = Eigen::Matrix<double, State::kSize + K, 1>;
template <int K>
using StateMatrixOf = Eigen::Matrix<double, State::kSize + K, State::kSize + K>;
template <int K>
using ObsJacobianOf = Eigen::Matrix<double, Obs::kSize, State::kSize + K>;
using StateVector = StateVectorOf<0>;
using StateMatrix = StateMatrixOf<0>;
using ObsVector = Eigen::Matrix<double, Obs::kSize, 1>;
using ObsJacobian = ObsJacobianOf<0>;
// The dynamic block: F = [[F9, 0, B], [0, I3, 0], [0, 0, IK]] (the wind neither drives nor is
// driven by f; the offsets drive the dynamic states through B and are constant).
using DynamicMatrix = Eigen::Matrix<double, State::kDynamic, State::kDynamic>;
using DynamicVector = Eigen::Matrix<double, State::kDynamic, 1>;
using Mat36 = Eigen::Matrix<double, 3, 6>;

// Which coefficient each offset state offsets: param[i] (a Param index, one of kOffsetCoefficients)
// for state State::kOffset + i, i < count, in the order of kOffsetCoefficients.
struct OffsetLayout {
  int count = 0;
  std::array<int, kNumOffsetCoefficients> param{};

  // The estimated coefficients of `options` (none when disabled).
  static OffsetLayout Of(const OffsetOptions& options);
};

// Everything the model needs besides the state: the estimator's own aircraft, the air density and
// the offset layout (empty for the plain filter).
struct EkfModelConstants {
  Aircraft aircraft;
  MassProperties mass;
  double rho_kg_m3 = 1.225;
  double gravity_m_s2 = kGravity;
  OffsetLayout offsets;

  EkfModelConstants() = default;
  EkfModelConstants(const Aircraft& ac, double rho)
      : aircraft(ac), mass(ac.mass_kg, ac.Inertia()), rho_kg_m3(rho) {}
};

template <typename T>
using StateVectorT = Eigen::Matrix<T, State::kSize, 1>;
template <typename T>
using ObsVectorT = Eigen::Matrix<T, Obs::kSize, 1>;

// The estimator's model parameters with the offsets of x added (x has State::kSize +
// k.offsets.count entries).
template <typename T, int N>
ModelParameters<T> StateModelParameters(const EkfModelConstants& k,
                                        const Eigen::Matrix<T, N, 1>& x) {
  if (k.offsets.count != N - State::kSize) {
    throw std::invalid_argument(
        "StateModelParameters: state size does not match the offset layout");
  }
  ModelParameters<T> params = k.aircraft.params.template Cast<T>();
  for (int i = 0; i < N - State::kSize; ++i) {
    params[k.offsets.param[static_cast<std::size_t>(i)]] += x(State::kOffset + i);
  }
  return params;
}

// Aerodynamic and propulsive forces and moments (body axes) at the state's air-relative velocity
// and rates, through the shared templated model (with the state's offsets added to the
// coefficients).
template <typename T, int N>
ForcesMoments<T> StateForcesMoments(const EkfModelConstants& k, const Eigen::Matrix<T, N, 1>& x,
                                    const Controls<double>& u) {
  const Controls<T> uc{T(u.delta_a), T(u.delta_e), T(u.delta_p)};
  const ModelParameters<T> params = StateModelParameters(k, x);
  return ComputeForcesMoments(k.aircraft, params, Vec3<T>(x.template segment<3>(State::kU)),
                              Vec3<T>(x.template segment<3>(State::kP)), uc, T(k.rho_kg_m3));
}

// dx/dt = f(x, u) through the shared templated model; the offsets are constant.
template <typename T, int N>
Eigen::Matrix<T, N, 1> ProcessDerivative(const EkfModelConstants& k,
                                         const Eigen::Matrix<T, N, 1>& x,
                                         const Controls<double>& u) {
  const Vec3<T> v_air = x.template segment<3>(State::kU);
  const Vec3<T> omega = x.template segment<3>(State::kP);
  const ForcesMoments<T> fm = StateForcesMoments(k, x, u);
  Eigen::Matrix<T, N, 1> d;
  d.template segment<3>(State::kU) =
      TranslationalAcceleration(k.mass, v_air, omega, fm.force_body,
                                GravityBody(x(State::kTheta), x(State::kPhi), k.gravity_m_s2));
  d.template segment<3>(State::kP) = AngularAcceleration(k.mass, omega, fm.moment_body);
  d.template segment<3>(State::kPsi) = EulerRates(x(State::kTheta), x(State::kPhi), omega);
  d.template tail<N - State::kWindN>().setZero();
  return d;
}

// z = h(x, u) of docs/method.md §6 through the shared templated model.
template <typename T, int N>
ObsVectorT<T> Observation(const EkfModelConstants& k, const Eigen::Matrix<T, N, 1>& x,
                          const Controls<double>& u) {
  const Vec3<T> v_air = x.template segment<3>(State::kU);
  const Vec3<T> omega = x.template segment<3>(State::kP);
  const ForcesMoments<T> fm = StateForcesMoments(k, x, u);
  ObsVectorT<T> z;
  z.template segment<3>(Obs::kVn) =
      RotationNedFromBody(x(State::kPsi), x(State::kTheta), x(State::kPhi)) * v_air +
      x.template segment<3>(State::kWindN);
  z.template segment<3>(Obs::kP) = omega;
  z.template segment<3>(Obs::kPsi) = x.template segment<3>(State::kPsi);
  z.template segment<3>(Obs::kAx) = fm.force_body / T(k.mass.mass_kg);
  using std::sqrt;
  z(Obs::kAirspeed) = sqrt(v_air.squaredNorm());
  return z;
}

// Sines and cosines of the Euler angles of one evaluation point, computed once.
struct EulerTrig {
  double s_psi, c_psi, s_theta, c_theta, s_phi, c_phi;
  static EulerTrig Of(double psi, double theta, double phi);
  Mat3d RotationNedFromBody() const;  // equals aerosens::RotationNedFromBody(psi, theta, phi)
};

// Aerodynamic forces and moments with their exact derivatives with respect to [u, v, w, p, q, r].
struct AeroLinearization {
  ForcesMoments<double> fm;  // values from ComputeForcesMoments
  Mat36 d_force;             // N per (m/s, rad/s)
  Mat36 d_moment;            // N m per (m/s, rad/s)
};

// The fast path for K offset states (EkfModel: K = 0). Holds no per-step state; all methods are
// allocation-free. The constructor throws std::invalid_argument when constants.offsets.count != K.
template <int K>
class EkfModelT {
 public:
  static constexpr int kSize = State::kSize + K;
  using StateVec = StateVectorOf<K>;
  using StateMat = StateMatrixOf<K>;
  // df/d(offsets) of the dynamic rows: B of F = I + dt [[A, 0, B], [0, 0, 0], [0, 0, 0]].
  using OffsetColumns = Eigen::Matrix<double, State::kDynamic, K>;
  // d(specific force)/d(offsets).
  using AccelOffsetColumns = Eigen::Matrix<double, 3, K>;

  explicit EkfModelT(const EkfModelConstants& constants);

  const EkfModelConstants& constants() const { return k_; }

  // Aerodynamics at (v_air_body, omega) with controls u and the model parameters c (the estimator
  // aircraft's with the offsets added), and their Jacobian.
  void LinearizeAero(const Vec3d& v_air_body, const Vec3d& omega, const Controls<double>& u,
                     const ModelParameters<double>& c, AeroLinearization* out) const;
  // The same with the estimator aircraft's own parameters (no offsets).
  void LinearizeAero(const Vec3d& v_air_body, const Vec3d& omega, const Controls<double>& u,
                     AeroLinearization* out) const {
    LinearizeAero(v_air_body, omega, u, k_.aircraft.params, out);
  }

  // The estimator aircraft's parameters with the offsets of x added, in *scratch (returns the
  // aircraft's own parameters, untouched, when K = 0).
  const ModelParameters<double>& Parameters(const StateVec& x,
                                            ModelParameters<double>* scratch) const;
  // f from the aerodynamics fm at x (shared by Process and Derivative).
  void DerivativeFrom(const StateVec& x, const EulerTrig& trig, const ForcesMoments<double>& fm,
                      DynamicVector* f) const;

  // f(x, u) and A = df/dx restricted to the dynamic block (the wind rows and columns of df/dx are
  // zero), and B = df/d(offsets) of the dynamic rows (when K > 0; may be null for K = 0). `trig`
  // must be EulerTrig::Of(x's Euler angles). `aero` receives the aerodynamics at x.
  void Process(const StateVec& x, const Controls<double>& u, const EulerTrig& trig,
               DynamicVector* f, DynamicMatrix* a, AeroLinearization* aero,
               OffsetColumns* b = nullptr) const;

  // f(x, u) alone (Process without the Jacobians); `fm` receives the aerodynamics at x.
  void Derivative(const StateVec& x, const Controls<double>& u, const EulerTrig& trig,
                  DynamicVector* f, ForcesMoments<double>* fm) const;

  // Specific force (F / m) at x and its Jacobian with respect to [u, v, w, p, q, r], and with
  // respect to the offsets (when K > 0; may be null for K = 0). `aero` receives the aerodynamics
  // at x and d_force; its d_moment, which the specific force does not need, is NaN.
  void Accelerometer(const StateVec& x, const Controls<double>& u, Vec3d* a, Mat36* h,
                     AeroLinearization* aero, AccelOffsetColumns* h_offsets = nullptr) const;

  // GNSS velocity R V_b + W and its Jacobians with respect to V_b (= R), the Euler angles (3x3);
  // the Jacobian with respect to the wind is the identity.
  static void GnssVelocity(const StateVec& x, const EulerTrig& trig, Vec3d* v_ned, Mat3d* h_v_air,
                           Mat3d* h_euler);

  // Full 13-row observation and Jacobian (for tests and diagnostics; the filter uses the parts
  // above).
  void ObserveAll(const StateVec& x, const Controls<double>& u, ObsVector* z,
                  ObsJacobianOf<K>* h) const;
  // Full (12 + K)-square F = I + dt df/dx and x + dt f (for tests).
  void EulerStep(const StateVec& x, const Controls<double>& u, double dt, StateVec* x_next,
                 StateMat* f_jac) const;

 private:
  // LinearizeAero, with d_moment only when kMoments (NaN otherwise).
  template <bool kMoments>
  void Linearize(const Vec3d& v_air_body, const Vec3d& omega, const Controls<double>& u,
                 const ModelParameters<double>& c, AeroLinearization* out) const;
  // Linearize at x's air velocity and rates with the parameters of x (offsets added when K > 0).
  template <bool kMoments>
  void LinearizeAeroAt(const StateVec& x, const Controls<double>& u, AeroLinearization* aero) const;
  // d(force_body)/d(offsets) and d(moment_body)/d(offsets) at v_air_body, whose aerodynamics are
  // `aero`.
  void OffsetDerivatives(const Vec3d& v_air_body, const AeroLinearization& aero,
                         Eigen::Matrix<double, 3, K>* d_force,
                         Eigen::Matrix<double, 3, K>* d_moment) const;

  EkfModelConstants k_;
  Mat3d inertia_;
  Mat3d inertia_inv_;
  double inv_mass_;  // 1 / mass
};

using EkfModel = EkfModelT<0>;

extern template class EkfModelT<0>;
extern template class EkfModelT<1>;
extern template class EkfModelT<2>;
extern template class EkfModelT<3>;
extern template class EkfModelT<4>;
extern template class EkfModelT<5>;

}  // namespace aerosens
