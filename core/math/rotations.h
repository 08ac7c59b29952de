// Rotations between the NED, body and wind frames (docs/method.md §1), templated on the scalar type so that
// Ceres jets flow through them.
//
// Euler angles eta = [psi, theta, phi] (yaw, pitch, roll) in the aerospace 3-2-1 sequence.
// R_ned_body rotates body-axis vectors into NED: v_ned = R_ned_body * v_body (docs/method.md's R_gb).
// R_body_wind rotates wind-axis vectors into body axes: v_body = R_body_wind * v_wind
// (Beard & McLain, "Small Unmanned Aircraft", eq. 2.4-2.7).
#pragma once

#include <cmath>

#include "core/math/types.h"

namespace aerosens {

template <typename T>
Mat3<T> RotationNedFromBody(const T& psi, const T& theta, const T& phi) {
  using std::cos;
  using std::sin;
  const T cps = cos(psi), sps = sin(psi);
  const T cth = cos(theta), sth = sin(theta);
  const T cph = cos(phi), sph = sin(phi);
  Mat3<T> r;
  r << cth * cps, sph * sth * cps - cph * sps, cph * sth * cps + sph * sps, cth * sps,
      sph * sth * sps + cph * cps, cph * sth * sps - sph * cps, -sth, sph * cth, cph * cth;
  return r;
}

// Euler-rate matrix T(eta): d[psi, theta, phi]/dt = T * [p, q, r]. Singular at theta = +-90 deg.
template <typename T>
Vec3<T> EulerRates(const T& theta, const T& phi, const Vec3<T>& omega) {
  using std::cos;
  using std::sin;
  using std::tan;
  const T cph = cos(phi), sph = sin(phi);
  const T cth = cos(theta), tth = tan(theta);
  const T p = omega(0), q = omega(1), r = omega(2);
  Vec3<T> d;
  d(0) = (sph * q + cph * r) / cth;      // psi_dot
  d(1) = cph * q - sph * r;              // theta_dot
  d(2) = p + (sph * q + cph * r) * tth;  // phi_dot
  return d;
}

// Wind-to-body rotation from the cosines and sines of alpha and beta.
template <typename T>
Mat3<T> RotationBodyFromWindCosSin(const T& ca, const T& sa, const T& cb, const T& sb) {
  Mat3<T> r;
  r << ca * cb, -ca * sb, -sa, sb, cb, T(0), sa * cb, -sa * sb, ca;
  return r;
}

// Wind-to-body rotation for angle of attack alpha and sideslip beta.
template <typename T>
Mat3<T> RotationBodyFromWind(const T& alpha, const T& beta) {
  using std::cos;
  using std::sin;
  return RotationBodyFromWindCosSin<T>(cos(alpha), sin(alpha), cos(beta), sin(beta));
}

// The same rotation from the air-relative body velocity [u, v, w] and its norm V > 0, without
// trigonometric calls: cos(alpha) = u / |(u, w)|, sin(alpha) = w / |(u, w)|, cos(beta) = |(u, w)| / V,
// sin(beta) = v / V (alpha = atan2(w, u), beta = asin(v / V) as in ComputeAirData). When u = w = 0
// (alpha undefined) alpha = atan2(w, u) is used, as ComputeAirData does.
template <typename T>
Mat3<T> RotationBodyFromWindOfVelocity(const Vec3<T>& v_air_body, const T& airspeed) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  const T& u = v_air_body(0);
  const T& w = v_air_body(2);
  const T uw = sqrt(u * u + w * w);
  T ca, sa;
  if (uw > T(0)) {
    ca = u / uw;
    sa = w / uw;
  } else {
    const T alpha = atan2(w, u);
    ca = cos(alpha);
    sa = sin(alpha);
  }
  const T cb = uw / airspeed, sb = v_air_body(1) / airspeed;
  return RotationBodyFromWindCosSin(ca, sa, cb, sb);
}

// Euler angles [psi, theta, phi] of a rotation matrix R_ned_body (3-2-1 sequence).
template <typename T>
Vec3<T> EulerFromRotation(const Mat3<T>& r_ned_body) {
  using std::asin;
  using std::atan2;
  T s = -r_ned_body(2, 0);
  if (s > T(1)) s = T(1);
  if (s < T(-1)) s = T(-1);
  return Vec3<T>(atan2(r_ned_body(1, 0), r_ned_body(0, 0)), asin(s),
                 atan2(r_ned_body(2, 1), r_ned_body(2, 2)));
}

// Unit quaternion (body to NED) from 3-2-1 Euler angles.
template <typename T>
Quat<T> QuaternionFromEuler(const T& psi, const T& theta, const T& phi) {
  using std::cos;
  using std::sin;
  const T cy = cos(psi / T(2)), sy = sin(psi / T(2));
  const T cp = cos(theta / T(2)), sp = sin(theta / T(2));
  const T cr = cos(phi / T(2)), sr = sin(phi / T(2));
  return Quat<T>(cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy,
                 cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy);
}

// Wraps an angle to (-pi, pi].
inline double WrapPi(double a) {
  if (a > -kPi && a <= kPi) return a;  // what remainder gives there, without its cost
  a = std::remainder(a, 2.0 * kPi);
  if (a <= -kPi) a += 2.0 * kPi;
  return a;
}

// Air data of an air-relative body velocity [u, v, w]: airspeed, alpha = atan2(w, u), beta = asin(v / V).
template <typename T>
struct AirData {
  T airspeed;
  T alpha;
  T beta;
};

template <typename T>
AirData<T> ComputeAirData(const Vec3<T>& v_air_body) {
  using std::asin;
  using std::atan2;
  using std::sqrt;
  AirData<T> a;
  a.airspeed = sqrt(v_air_body.squaredNorm());
  a.alpha = atan2(v_air_body(2), v_air_body(0));
  a.beta = asin(v_air_body(1) / a.airspeed);
  return a;
}

// Air-relative body velocity of airspeed V, angle of attack alpha and sideslip beta (the inverse of
// ComputeAirData): V_b = V [cos(alpha) cos(beta), sin(beta), sin(alpha) cos(beta)].
template <typename T>
Vec3<T> AirVelocityBody(const T& airspeed, const T& alpha, const T& beta) {
  using std::cos;
  using std::sin;
  const T ca = cos(alpha), sa = sin(alpha), cb = cos(beta), sb = sin(beta);
  return Vec3<T>(airspeed * (ca * cb), airspeed * sb, airspeed * (sa * cb));
}

}  // namespace aerosens
