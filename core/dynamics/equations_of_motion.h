// Rigid-body equations of motion of docs/method.md §2, templated on the scalar type and shared by the
// simulator (RK4 on the truth state) and the EKF (forward-Euler prediction and its Jacobian).
//
//   m dV/dt = F + R_body_ned [0, 0, m g] - omega x (m V)       (translational, body axes)
//   J domega/dt = M - omega x (J omega)                        (rotational)
//
// V is the body-axis velocity that is integrated: the ground velocity in the simulator, or the
// air-relative velocity in the EKF (identical equations when the wind is constant in NED, which is the
// EKF's wind model). F and M come from aero_model.h with the air-relative velocity.
#pragma once

#include "core/math/types.h"

namespace aerosens {

// Precomputed inertia and its inverse (double; the EKF and simulator never differentiate w.r.t. J).
struct MassProperties {
  double mass_kg = 1.0;
  Mat3d inertia = Mat3d::Identity();
  Mat3d inertia_inv = Mat3d::Identity();

  MassProperties() = default;
  MassProperties(double mass, const Mat3d& j)
      : mass_kg(mass), inertia(j), inertia_inv(j.inverse()) {}
};

// dV/dt in body axes, m/s^2. `gravity_body` = R_body_ned [0, 0, g].
template <typename T>
Vec3<T> TranslationalAcceleration(const MassProperties& mp, const Vec3<T>& v_body,
                                  const Vec3<T>& omega, const Vec3<T>& force_body,
                                  const Vec3<T>& gravity_body) {
  return force_body / T(mp.mass_kg) + gravity_body - omega.cross(v_body);
}

// m v for a constant 3x3 matrix (inertia or its inverse) and a vector of T, written out so that it
// inlines and needs no cast of m to T. Each row is summed left to right; with the zero products of
// inertia of a symmetric airframe (Jxy = Jyz = 0, Aircraft::Inertia) the result equals Eigen's m * v
// bit for bit. Declared inline so that GCC's -O2 inliner takes it (and AngularAcceleration) into
// the simulator's derivative and the EKF instead of calling them.
template <typename T>
inline Vec3<T> MultiplyConstantMatrix(const Mat3d& m, const Vec3<T>& v) {
  return Vec3<T>(m(0, 0) * v(0) + m(0, 1) * v(1) + m(0, 2) * v(2),
                 m(1, 0) * v(0) + m(1, 1) * v(1) + m(1, 2) * v(2),
                 m(2, 0) * v(0) + m(2, 1) * v(1) + m(2, 2) * v(2));
}

// domega/dt in body axes, rad/s^2.
template <typename T>
inline Vec3<T> AngularAcceleration(const MassProperties& mp, const Vec3<T>& omega,
                                   const Vec3<T>& moment_body) {
  const Vec3<T> j_omega = MultiplyConstantMatrix(mp.inertia, omega);
  return MultiplyConstantMatrix(mp.inertia_inv, Vec3<T>(moment_body - omega.cross(j_omega)));
}

// Gravity in body axes for Euler angles (theta, phi): R_body_ned [0, 0, g].
template <typename T>
Vec3<T> GravityBody(const T& theta, const T& phi, double g) {
  using std::cos;
  using std::sin;
  return Vec3<T>(-T(g) * sin(theta), T(g) * cos(theta) * sin(phi), T(g) * cos(theta) * cos(phi));
}

}  // namespace aerosens
