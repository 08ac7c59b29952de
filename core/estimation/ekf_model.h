// Process and observation models of the aerodynamic-model EKF (METHOD.md §6) with exact Jacobians.
//
// State x (12):  [u, v, w]     m/s    air-relative velocity, body axes
//                [p, q, r]     rad/s  body rates
//                [psi, theta, phi]  rad  3-2-1 Euler angles (body to NED)
//                [wn, we, wd]  m/s    wind, NED (constant between steps: dW/dt = 0)
// Controls u:    delta_a, delta_e (rad), delta_p (0..1), held over a step.
// Observation z (13): [Vn, Ve, Vd] = R_ned_body V_b + W (GNSS), [p, q, r] and [psi, theta, phi]
// (INS),
//                [ax, ay, az] = (F_thrust + R_body_wind F_aero) / m (accelerometer specific force
//                predicted by the aerodynamic model), V = |V_b| (airspeed).
//
// ProcessDerivative and Observation below are the definition: they call the shared,
// scalar-templated model of core/aircraft/aero_model.h and core/dynamics/equations_of_motion.h (the
// simulator's own equations), so with T = ceres::Jet they give exact Jacobians for tests. EkfModel
// is the fast path used per filter step: the same model functions for the values (double),
// hand-derived Jacobians, the trigonometry of each evaluation point computed once, and only the
// non-zero blocks filled. Tests check its values against the templated definition and its Jacobians
// against central finite differences and jets (tests/core/estimation/ekf_model_test.cc).
#pragma once

#include <Eigen/Dense>

#include "core/aircraft/aero_model.h"
#include "core/aircraft/aircraft.h"
#include "core/dynamics/equations_of_motion.h"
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
  // Number of leading states that the dynamics f depends on or changes (all but the wind).
  static constexpr int kDynamic = kWindN;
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

using StateVector = Eigen::Matrix<double, State::kSize, 1>;
using StateMatrix = Eigen::Matrix<double, State::kSize, State::kSize>;
using ObsVector = Eigen::Matrix<double, Obs::kSize, 1>;
using ObsJacobian = Eigen::Matrix<double, Obs::kSize, State::kSize>;
// The dynamic block: F = [[F9, 0], [0, I3]] (the wind neither drives nor is driven by f).
using DynamicMatrix = Eigen::Matrix<double, State::kDynamic, State::kDynamic>;
using Mat36 = Eigen::Matrix<double, 3, 6>;

// Everything the model needs besides the state: the estimator's own aircraft and the air density.
struct EkfModelConstants {
  Aircraft aircraft;
  MassProperties mass;
  double rho_kg_m3 = 1.225;
  double gravity_m_s2 = kGravity;

  EkfModelConstants() = default;
  EkfModelConstants(const Aircraft& ac, double rho)
      : aircraft(ac), mass(ac.mass_kg, ac.Inertia()), rho_kg_m3(rho) {}
};

template <typename T>
using StateVectorT = Eigen::Matrix<T, State::kSize, 1>;
template <typename T>
using ObsVectorT = Eigen::Matrix<T, Obs::kSize, 1>;

// Aerodynamic and propulsive forces and moments (body axes) at the state's air-relative velocity and
// rates, through the shared templated model.
template <typename T>
ForcesMoments<T> StateForcesMoments(const EkfModelConstants& k, const StateVectorT<T>& x,
                                    const Controls<double>& u) {
  const Controls<T> uc{T(u.delta_a), T(u.delta_e), T(u.delta_p)};
  const ModelParameters<T> params = k.aircraft.params.template Cast<T>();
  return ComputeForcesMoments(k.aircraft, params, Vec3<T>(x.template segment<3>(State::kU)),
                              Vec3<T>(x.template segment<3>(State::kP)), uc, T(k.rho_kg_m3));
}

// dx/dt = f(x, u) of METHOD.md §6 through the shared templated model.
template <typename T>
StateVectorT<T> ProcessDerivative(const EkfModelConstants& k, const StateVectorT<T>& x,
                                  const Controls<double>& u) {
  const Vec3<T> v_air = x.template segment<3>(State::kU);
  const Vec3<T> omega = x.template segment<3>(State::kP);
  const ForcesMoments<T> fm = StateForcesMoments(k, x, u);
  StateVectorT<T> d;
  d.template segment<3>(State::kU) =
      TranslationalAcceleration(k.mass, v_air, omega, fm.force_body,
                                GravityBody(x(State::kTheta), x(State::kPhi), k.gravity_m_s2));
  d.template segment<3>(State::kP) = AngularAcceleration(k.mass, omega, fm.moment_body);
  d.template segment<3>(State::kPsi) = EulerRates(x(State::kTheta), x(State::kPhi), omega);
  d.template segment<3>(State::kWindN).setZero();
  return d;
}

// z = h(x, u) of METHOD.md §6 through the shared templated model.
template <typename T>
ObsVectorT<T> Observation(const EkfModelConstants& k, const StateVectorT<T>& x,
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

// The fast path. Holds no per-step state; all methods are allocation-free.
class EkfModel {
 public:
  explicit EkfModel(const EkfModelConstants& constants);

  const EkfModelConstants& constants() const { return k_; }

  // Aerodynamics at (v_air_body, omega) with controls u, and their Jacobian.
  void LinearizeAero(const Vec3d& v_air_body, const Vec3d& omega, const Controls<double>& u,
                     AeroLinearization* out) const;

  // f(x, u) and A = df/dx restricted to the dynamic block (the wind rows and columns of df/dx are
  // zero). `trig` must be EulerTrig::Of(x's Euler angles). `aero` receives the aerodynamics at x.
  void Process(const StateVector& x, const Controls<double>& u, const EulerTrig& trig,
               Eigen::Matrix<double, State::kDynamic, 1>* f, DynamicMatrix* a,
               AeroLinearization* aero) const;

  // Specific force (F / m) at x and its Jacobian with respect to [u, v, w, p, q, r].
  void Accelerometer(const StateVector& x, const Controls<double>& u, Vec3d* a, Mat36* h,
                     AeroLinearization* aero) const;

  // GNSS velocity R V_b + W and its Jacobians with respect to V_b (= R), the Euler angles (3x3);
  // the Jacobian with respect to the wind is the identity.
  static void GnssVelocity(const StateVector& x, const EulerTrig& trig, Vec3d* v_ned,
                           Mat3d* h_v_air, Mat3d* h_euler);

  // Full 13-row observation and Jacobian (for tests and diagnostics; the filter uses the parts
  // above).
  void ObserveAll(const StateVector& x, const Controls<double>& u, ObsVector* z,
                  ObsJacobian* h) const;
  // Full 12x12 F = I + dt df/dx and x + dt f (for tests).
  void EulerStep(const StateVector& x, const Controls<double>& u, double dt, StateVector* x_next,
                 StateMatrix* f_jac) const;

 private:
  EkfModelConstants k_;
  Mat3d inertia_;
  Mat3d inertia_inv_;
};

}  // namespace aerosens
