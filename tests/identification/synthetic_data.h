// Synthetic fit data generated directly from the aerodynamic model for the identification tests:
// prescribed smooth air data (airspeed, alpha, beta), attitude, rates and controls; the ground
// velocity from the wind triangle V_g = R_ned_body V_b + W(t); the specific force and airspeed from
// the truth model plus Gaussian noise (white, or first-order autoregressive for the
// coloured-residual tests).
#pragma once

#include <cmath>
#include <functional>

#include "core/aircraft/aero_model.h"
#include "core/aircraft/aircraft.h"
#include "core/atmosphere/isa.h"
#include "core/math/random.h"
#include "core/math/rotations.h"
#include "identification/fit_data.h"

namespace aerosens::testing {

using identification::FitData;
using identification::FitSample;

struct SyntheticOptions {
  int samples = 3000;
  double dt_s = 0.02;
  double accel_sigma = 0.1;     // m/s^2
  double airspeed_sigma = 1.0;  // m/s
  double ar_coefficient = 0.0;  // AR(1) coefficient of the accelerometer noise (0 = white)
  double moment_sigma = 0.05;   // N m, noise of the moments implied by omega_dot
  std::uint64_t seed = 1;
  bool constant_alpha =
      false;             // alpha, beta, rates, elevator and airspeed held constant (level flight)
  bool level = false;    // wings level, constant heading and pitch
  double alpha0 = 0.06;  // rad
};

inline std::string AircraftConfigPath(const std::string& name) {
  return std::string(AEROSENS_SOURCE_DIR) + "/configs/aircraft/" + name;
}

inline FitData MakeSyntheticData(const Aircraft& truth, const SyntheticOptions& o,
                                 const std::function<Vec3d(double)>& wind) {
  FitData d;
  d.density_kg_m3 = IsaDensity(50.0);
  Rng rng(o.seed, "synthetic");
  Vec3d ar_state = Vec3d::Zero();
  const double innovation_scale = std::sqrt(1.0 - o.ar_coefficient * o.ar_coefficient);
  for (int k = 0; k < o.samples; ++k) {
    const double t = k * o.dt_s;
    FitSample s;
    s.t_s = t;
    double v = 17.0 + 2.0 * std::sin(0.3 * t) + 1.0 * std::sin(1.1 * t + 0.4);
    double alpha = o.alpha0 + 0.04 * std::sin(0.9 * t + 0.3) + 0.02 * std::sin(2.3 * t);
    double beta = 0.03 * std::sin(0.7 * t) + 0.02 * std::sin(1.9 * t + 1.0);
    Vec3d omega(0.2 * std::sin(1.3 * t), 0.1 * std::sin(1.7 * t + 0.5),
                0.1 * std::sin(0.6 * t + 0.2));
    Controls<double> u{0.02 * std::sin(0.8 * t), 0.02 + 0.03 * std::sin(1.35 * t + 0.7),
                       0.5 + 0.2 * std::sin(0.45 * t)};
    Vec3d euler(0.15 * t, 0.05 + 0.05 * std::sin(0.5 * t), 0.4 * std::sin(0.21 * t));
    if (o.constant_alpha) {
      v = 17.0;
      alpha = o.alpha0;
      beta = 0.0;
      omega.setZero();
      u.delta_e = 0.02;
      u.delta_a = 0.0;
    }
    if (o.level) euler = Vec3d(0.3, 0.05, 0.0);
    const Vec3d v_air_body(v * std::cos(alpha) * std::cos(beta), v * std::sin(beta),
                           v * std::sin(alpha) * std::cos(beta));
    const Mat3d r_ned_body = RotationNedFromBody(euler(0), euler(1), euler(2));
    s.euler = euler;
    s.r_body_ned = r_ned_body.transpose();
    s.v_ground_ned = r_ned_body * v_air_body + wind(t);
    s.omega_body = omega;
    s.controls = u;
    const ForcesMoments<double> fm =
        ComputeForcesMoments(truth, truth.params, v_air_body, omega, u, d.density_kg_m3);
    Vec3d noise(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    ar_state = o.ar_coefficient * ar_state + innovation_scale * noise;
    s.specific_force_body = fm.force_body / truth.mass_kg + o.accel_sigma * ar_state;
    // Angular acceleration consistent with the truth moments (rigid-body rotational equation) plus
    // noise.
    const Mat3d j = truth.Inertia();
    const Vec3d m_noise(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    s.omega_dot_body =
        j.inverse() * (fm.moment_body + o.moment_sigma * m_noise - omega.cross(j * omega));
    s.airspeed_m_s = v + o.airspeed_sigma * rng.Gaussian();
    s.alpha_vane_rad = alpha;
    s.beta_vane_rad = beta;
    d.samples.push_back(s);
    d.truth_wind_ned.push_back(wind(t));
  }
  d.has_omega_dot = true;
  d.report.samples = d.samples.size();
  return d;
}

}  // namespace aerosens::testing
