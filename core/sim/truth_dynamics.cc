#include "core/sim/truth_dynamics.h"

#include <cmath>

#include "core/atmosphere/isa.h"
#include "core/math/rotations.h"

namespace aerosens {
namespace {

// Air data of v_air_body (ComputeAirData) and R_body_wind (RotationBodyFromWindOfVelocity) in one
// pass that shares their square roots and divides once by each (their quotients equal to rounding);
// alpha = atan(w / u) when u > 0, which equals atan2(w, u) to rounding and costs less (glibc),
// atan2 otherwise.
void AirDataAndWindRotation(const Vec3d& v_air_body, AirData<double>* air, Mat3d* r_body_wind) {
  const double u = v_air_body(0), v = v_air_body(1), w = v_air_body(2);
  const double uw = std::sqrt(u * u + w * w);
  air->airspeed = std::sqrt(u * u + v * v + w * w);
  air->alpha = u > 0.0 ? std::atan(w / u) : std::atan2(w, u);
  const double inv_airspeed = 1.0 / air->airspeed;
  const double sb = v * inv_airspeed;
  air->beta = std::asin(sb);
  double ca, sa;
  if (uw > 0.0) {
    const double inv_uw = 1.0 / uw;
    ca = u * inv_uw;
    sa = w * inv_uw;
  } else {
    ca = std::cos(air->alpha);
    sa = std::sin(air->alpha);
  }
  *r_body_wind = RotationBodyFromWindCosSin(ca, sa, uw * inv_airspeed, sb);
}

}  // namespace

TruthVector MakeTruthState(const Vec3d& position_ned, const Vec3d& v_ground_body,
                           const Quatd& q_ned_body, const Vec3d& omega_body) {
  const Quatd q = q_ned_body.normalized();
  TruthVector x;
  x << position_ned, v_ground_body, q.w(), q.x(), q.y(), q.z(), omega_body;
  return x;
}

Vec3d TruthEuler(const TruthVector& x) {
  return EulerFromRotation<double>(TruthRotationNedBody(x));
}

TruthDynamics::TruthDynamics(const Aircraft& aircraft, const TruthForceOptions& options)
    : aircraft_(aircraft), mass_(aircraft.mass_kg, aircraft.Inertia()), options_(options) {}

double TruthDynamics::Density(const TruthVector& x) const {
  return options_.density_override_kg_m3 > 0.0 ? options_.density_override_kg_m3
                                               : IsaDensity(-x(kTruthPd));
}

TruthVector TruthDynamics::Derivative(const TruthVector& x, const Controls<double>& u,
                                      const Vec3d& wind_ned, TruthOutputs* outputs) const {
  return DerivativeAtDensity(x, u, wind_ned, Density(x), outputs);
}

TruthVector TruthDynamics::DerivativeAtDensity(const TruthVector& x, const Controls<double>& u,
                                               const Vec3d& wind_ned, double rho,
                                               TruthOutputs* outputs) const {
  const double qw = x(kTruthQw), qx = x(kTruthQx), qy = x(kTruthQy), qz = x(kTruthQz);
  const Mat3d r_ned_body = TruthRotationNedBody(x);
  const Vec3d v_ground_body(x(kTruthU), x(kTruthV), x(kTruthW));
  const Vec3d omega(x(kTruthP), x(kTruthQ), x(kTruthR));

  const Vec3d v_air_body = v_ground_body - r_ned_body.transpose() * wind_ned;

  ForcesMoments<double> fm_local;
  ForcesMoments<double>& fm = outputs != nullptr ? outputs->forces : fm_local;
  Vec3d force_body = Vec3d::Zero();
  Vec3d moment_body = Vec3d::Zero();
  if (options_.aerodynamics) {
    AirData<double> air;
    Mat3d r_body_wind;
    AirDataAndWindRotation(v_air_body, &air, &r_body_wind);
    fm = ComputeForcesMomentsFromAirData(aircraft_, aircraft_.params, air, r_body_wind, omega, u,
                                         rho);
    force_body = fm.force_body;
    moment_body = fm.moment_body;
  }
  // R_body_ned [0, 0, g] is the third row of R_ned_body times g.
  const Vec3d gravity_body = options_.gravity
                                 ? Vec3d(options_.gravity_m_s2 * r_ned_body.row(2).transpose())
                                 : Vec3d::Zero();

  const Vec3d v_dot =
      TranslationalAcceleration(mass_, v_ground_body, omega, force_body, gravity_body);
  const Vec3d omega_dot = AngularAcceleration(mass_, omega, moment_body);
  const Vec3d p_dot = r_ned_body * v_ground_body;

  TruthVector d;
  d(kTruthPn) = p_dot(0);
  d(kTruthPe) = p_dot(1);
  d(kTruthPd) = p_dot(2);
  d(kTruthU) = v_dot(0);
  d(kTruthV) = v_dot(1);
  d(kTruthW) = v_dot(2);
  // q_dot = 0.5 q (x) [0, omega]
  const double p = omega(0), q = omega(1), rr = omega(2);
  d(kTruthQw) = -0.5 * (qx * p + qy * q + qz * rr);
  d(kTruthQx) = 0.5 * (qw * p + qy * rr - qz * q);
  d(kTruthQy) = 0.5 * (qw * q + qz * p - qx * rr);
  d(kTruthQz) = 0.5 * (qw * rr + qx * q - qy * p);
  d(kTruthP) = omega_dot(0);
  d(kTruthQ) = omega_dot(1);
  d(kTruthR) = omega_dot(2);

  if (outputs != nullptr) {
    outputs->v_air_body = v_air_body;
    outputs->specific_force_body = force_body / mass_.mass_kg;
    outputs->density_kg_m3 = rho;
  }
  return d;
}

void Rk4Step(const TruthDynamics& dynamics, const Controls<double>& u, const Vec3d& wind_begin_ned,
             const Vec3d& wind_end_ned, double dt_s, TruthVector* x) {
  TruthDensity density(dynamics.options());
  const TruthVector k1 = dynamics.DerivativeAtDensity(*x, u, wind_begin_ned, density.At(*x));
  Rk4Step(dynamics, u, wind_begin_ned, wind_end_ned, dt_s, k1, &density, x);
}

void Rk4Step(const TruthDynamics& dynamics, const Controls<double>& u, const Vec3d& wind_begin_ned,
             const Vec3d& wind_end_ned, double dt_s, const TruthVector& k1, TruthDensity* density,
             TruthVector* x) {
  Rk4StepWithMidWind(dynamics, u, Vec3d(0.5 * (wind_begin_ned + wind_end_ned)), wind_end_ned, dt_s,
                     k1, density, x);
}

void Rk4StepWithMidWind(const TruthDynamics& dynamics, const Controls<double>& u,
                        const Vec3d& wind_mid_ned, const Vec3d& wind_end_ned, double dt_s,
                        const TruthVector& k1, TruthDensity* density, TruthVector* x) {
  const TruthVector x2 = *x + (0.5 * dt_s) * k1;
  const TruthVector k2 = dynamics.DerivativeAtDensity(x2, u, wind_mid_ned, density->At(x2));
  const TruthVector x3 = *x + (0.5 * dt_s) * k2;
  const TruthVector k3 = dynamics.DerivativeAtDensity(x3, u, wind_mid_ned, density->At(x3));
  const TruthVector x4 = *x + dt_s * k3;
  const TruthVector k4 = dynamics.DerivativeAtDensity(x4, u, wind_end_ned, density->At(x4));
  *x += (dt_s / 6.0) * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  const double norm = x->segment<4>(kTruthQw).norm();
  x->segment<4>(kTruthQw) /= norm;
}

}  // namespace aerosens
