// Options of the wind estimators (configs/estimators/*.yaml; keys in docs/method.md §11): the
// aerodynamic-model EKF, the AMAE smoother, the direct calculation (docs/method.md §6-8) and the
// EKF with coefficient-offset states (§6.2).
//
// The in-class defaults are the ones of configs/estimators/default.yaml (a test checks that they
// agree) and are explained in docs/method.md. Units: SI and radians inside; in the YAML, angles are
// in keys ending in _deg and angular rates in keys ending in _deg_s.
//
// Noise conventions:
//   R = diag(sigma^2): measurement_noise holds 1-sigma values of each observation row.
//   Q = diag(q^2) dt:  process_noise holds continuous white-noise densities (per sqrt(Hz)) driving
//   each
//                      state, so a state with density q drifts by q sqrt(t) over t seconds whatever
//                      the INS rate. When wind_couples_air_velocity is set, the wind noise W enters
//                      as dW = n, dV_b = -R_body_ned n (a gust changes the air-relative velocity,
//                      not the ground velocity), which adds G diag(q_wind^2) G^T dt with G = [-R^T;
//                      0; 0; I].
//   P0 = diag(sigma^2): initial_sigma holds 1-sigma initial uncertainties.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>

#include "core/aircraft/parameters.h"
#include "core/math/types.h"

namespace aerosens {

class ConfigNode;

inline constexpr int kEstimatorFormatVersion = 1;

struct EkfOptions {
  // Measurement noise, 1-sigma, one per observation row [Vn, Ve, Vd, p, q, r, psi, theta, phi, ax,
  // ay, az, V] (docs/method.md §6). Defaults: the sensor sigmas of docs/method.md §3.
  Vec3d sigma_gnss_velocity_m_s = Vec3d::Constant(0.3);         // m/s
  Vec3d sigma_rate_rad_s = Vec3d::Constant(0.5 * kDegToRad);    // rad/s
  Vec3d sigma_attitude_rad = Vec3d::Constant(1.0 * kDegToRad);  // rad, [psi, theta, phi]
  Vec3d sigma_accel_m_s2 = Vec3d::Constant(0.1);                // m/s^2
  double sigma_airspeed_m_s = 1.0;                              // m/s

  // Process-noise densities, one per state [u, v, w, p, q, r, psi, theta, phi, wn, we, wd].
  Vec3d q_air_velocity_m_s2 = Vec3d::Constant(0.05);  // m/s^2/sqrt(Hz)
  Vec3d q_rate_rad_s2 = Vec3d::Constant(0.02);        // rad/s^2/sqrt(Hz)
  Vec3d q_attitude_rad_s = Vec3d::Constant(0.002);    // rad/s/sqrt(Hz), [psi, theta, phi]
  Vec3d q_wind_m_s2 = Vec3d(0.2, 0.2, 0.25);          // m/s^2/sqrt(Hz), [n, e, d]
  bool wind_couples_air_velocity = true;              // see the header comment

  // Initial 1-sigma uncertainty.
  Vec3d p0_air_velocity_m_s = Vec3d::Constant(1.0);          // m/s
  Vec3d p0_rate_rad_s = Vec3d::Constant(1.0 * kDegToRad);    // rad/s
  Vec3d p0_attitude_rad = Vec3d::Constant(2.0 * kDegToRad);  // rad
  Vec3d p0_wind_m_s = Vec3d::Constant(2.0);                  // m/s

  // Initial angle of attack: from the first accelerometer sample inverted through the lift model
  // (true), or zero (false). Either way the state starts from measurements only.
  bool initial_alpha_from_lift = true;
  // Air density used when the log's metadata has no density_kg_m3: ISA at this altitude.
  double altitude_m = 50.0;  // m above mean sea level
  // The covariance is tested for positive definiteness (Cholesky) every this many steps; finiteness
  // and positive diagonal are tested every step.
  int pd_check_interval_steps = 10;  // steps, >= 1
  // An INS interval longer than this is predicted in equal sub-steps no longer than it.
  double max_prediction_step_s = 0.02;  // s
};

struct AmaeOptions {
  bool enabled = true;
  double long_window_s = 15.0;  // s, T1 (long trailing window)
  double short_window_s = 1.0;  // s, T2 < T1 (short trailing window)
  double threshold_m_s = 0.5;   // m/s, d
  double gain_per_m_s = 1.0;    // 1/(m/s), k
  // Fixed weights a1 (long mean), a2 (short mean), a3 (raw estimate); each > 0, sum 1.
  double weight_long = 0.4;
  double weight_short = 0.4;
  double weight_raw = 0.2;
};

enum class GnssAlignment {
  kInterpolate,  // linear interpolation between the GNSS samples around each INS time
  kHold,         // the latest GNSS sample at or before each INS time
};

struct DirectOptions {
  bool enabled = true;
  GnssAlignment gnss_alignment = GnssAlignment::kInterpolate;
};

// The coefficients of the estimator's aerodynamic model that the offsets filter can carry an
// additive offset of, in the canonical order of the offset states (State::kOffset + i is the i-th
// estimated one of this list). Each enters the coefficient model linearly (aero_model.h).
inline constexpr int kNumOffsetCoefficients = 5;
inline constexpr std::array<Param, kNumOffsetCoefficients> kOffsetCoefficients = {
    kCL0, kCD0, kCLalpha, kCm0, kCYbeta};

struct OffsetCoefficientOptions {
  bool estimated = false;
  // Random walk d offset / dt = n, Q = q^2 dt: coefficient units per sqrt(s), >= 0.
  double process_noise_per_sqrt_s = 0.0;
  // 1-sigma of the offset's prior (initial value 0): coefficient units, > 0.
  double initial_sigma = 1.0;
};

// The EKF with offset states (estimates "ekf_offsets" and "ekf_offsets_amae"): the plain EKF's
// options plus one random-walk state per estimated coefficient, added to that coefficient of the
// estimator's model in the process model and the accelerometer observation.
struct OffsetOptions {
  bool enabled = true;
  // Indexed like kOffsetCoefficients. Default: CL0 and CD0 (docs/method.md §6.2 explains the
  // values).
  std::array<OffsetCoefficientOptions, kNumOffsetCoefficients> coefficients = {{
      {true, 1.0e-4, 0.1},   // CL0
      {true, 2.0e-5, 0.01},  // CD0
      {},                    // CLalpha
      {},                    // Cm0
      {},                    // CYbeta
  }};

  // How the offsets filter integrates its state over a covariance step h (a step of
  // EkfOptions::max_prediction_step_s, as the plain filter's): over the 10 ms INS interval forward
  // Euler leaves a systematic error in the mean during maneuvers that the offsets would absorb
  // (docs/method.md §6.2).
  //   kTaylor  x + h f + h^2/2 A f + h^3/6 A^2 f with A = df/dx, the Jacobian the covariance step
  //            forms anyway: the Taylor series of the mean, exact to second order and in the third
  //            order's linear part, with no further evaluation of the model (the default);
  //   kEuler   forward Euler in sub-steps no longer than max_prediction_step_s, each a further
  //            evaluation of the model's forces and moments.
  enum class StateIntegration { kTaylor, kEuler };
  StateIntegration state_integration = StateIntegration::kTaylor;
  // The sub-step of kEuler (unused by kTaylor).
  double max_prediction_step_s = 0.005;  // s, in [1e-4, 0.1]

  // Number of offset states: the estimated coefficients, 0 when disabled.
  int Count() const;
};

// "taylor" or "euler".
const char* StateIntegrationName(OffsetOptions::StateIntegration integration);

// Name of the i-th coefficient of kOffsetCoefficients ("CL0", ...).
std::string_view OffsetCoefficientName(int i);
// Comma-separated list of the supported coefficients, for error messages.
std::string OffsetCoefficientList();

struct EstimatorOptions {
  EkfOptions ekf;
  AmaeOptions amae;
  DirectOptions direct;
  OffsetOptions offsets;
};

// Reads the schema of configs/estimators/*.yaml from a mapping. Every key is optional with the
// default above; unknown keys, wrong types and out-of-range values are InputErrors naming file:line
// and key.
EstimatorOptions ParseEstimatorOptions(const ConfigNode& node);
EstimatorOptions LoadEstimatorOptions(const std::filesystem::path& path);

// Throws InputError "<context>: <field>: <what>" for the first out-of-range option, like the other
// options' validators (ValidateSimOptions, ValidateFitOptions, ...); for options built in code,
// such as sweeps.
void ValidateEstimatorOptions(const EstimatorOptions& options, const std::string& context);

}  // namespace aerosens
