// Options of the aerodynamic-model fit (identification/fit.h): which coefficients are free, how the
// wind is modelled, which sensor biases are estimated, which residual channels are used and their
// 1-sigma weights, the flight-path reconstruction that cleans the regressors, the robust loss,
// parameter bounds, the held-out validation part, the covariance and identifiability settings and
// the Ceres solver settings. One mapping of a fit config (configs/identification/*.yaml, keys in
// docs/identification.md) maps onto one FitOptions; every key is optional with the default below.
#pragma once

#include <array>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "core/flight_log/flight_segments.h"
#include "core/math/types.h"

namespace aerosens {
class ConfigNode;
}  // namespace aerosens

namespace aerosens::identification {

enum class WindModel {
  kFixed,            // wind known and held at WindFitOptions::fixed_ned (no wind unknowns)
  kConstant,         // one constant wind vector over the fitted window
  kPiecewiseLinear,  // knots every segment_s seconds, linear in between
};

enum class LossType { kNone, kHuber, kCauchy };

// Tri-state for optional residual channels: use when the log has the data, always, or never.
enum class UseChannel { kAuto, kYes, kNo };

// Defaults suit a log in turbulence: a constant wind leaves the gusts in the computed angle of
// attack, which biases the lift slope towards zero (errors in variables; docs/identification.md).
struct WindFitOptions {
  WindModel model = WindModel::kPiecewiseLinear;
  double segment_s = 0.2;  // s, knot spacing of the piecewise-linear wind (> 0)
  // Random-walk prior between adjacent knots: the change over dt has 1-sigma q sqrt(dt), q in m/s
  // per sqrt(s) (0 = no prior). A first-order gust process of intensity sigma and correlation time
  // tau has q = sigma sqrt(2 / tau) for short dt (Dryden at 50 m, default intensity: about 0.15).
  double random_walk_m_s_per_sqrt_s = 0.1;
  Vec3d fixed_ned = Vec3d::Zero();  // m/s, the wind of model kFixed
};

struct BiasFitOptions {
  std::array<bool, 3> accel_axes = {false, false,
                                    false};  // estimate an accelerometer bias on x, y, z
  bool airspeed_scale = false;               // estimate an airspeed scale factor
};

struct ResidualOptions {
  bool specific_force = true;            // a_x, a_y, a_z of the accelerometer against the model
  bool airspeed = true;                  // measured airspeed against |V_b|
  UseChannel vanes = UseChannel::kAuto;  // alpha and beta vanes against atan2(w, u), asin(v / V)
  bool moments = false;                  // moment equations with smoothed angular accelerations
  double angular_accel_window_s = 0.2;   // s, Savitzky-Golay window of the angular acceleration
};

// 1-sigma of each residual channel; every residual is divided by its sigma.
struct SigmaOptions {
  double accel_m_s2 = 0.1;            // m/s^2, each accelerometer axis (docs/method.md §3)
  double airspeed_m_s = 1.0;          // m/s
  double vane_rad = 1.0 * kDegToRad;  // rad (config key vane_deg)
  double moment_n_m = 0.05;           // N m, each body axis
};

// Flight-path reconstruction (identification/flight_path_reconstruction.h): smooths the INS
// attitude with the gyros and the GNSS velocity with the accelerometers before the fit, so that the
// regressors (V_b, alpha, beta) are not corrupted by white sensor noise (errors-in-variables bias).
struct ReconstructionOptions {
  bool enabled = true;
  double attitude_sigma_rad =
      1.0 * kDegToRad;  // rad, INS attitude noise (config key attitude_sigma_deg)
  double gyro_sigma_rad_s = 0.5 * kDegToRad;  // rad/s, gyro noise (config key gyro_sigma_deg_s)
  double gyro_bias_sigma_rad_s =
      1.0 * kDegToRad;  // rad/s, prior 1-sigma of the gyro bias (gyro_bias_sigma_deg_s)
  double gyro_bias_walk_rad_s = 1e-4;    // rad/s per sqrt(s), gyro bias random walk
  double gnss_velocity_sigma_m_s = 0.3;  // m/s, GNSS velocity noise
  double accel_sigma_m_s2 = 0.1;         // m/s^2, accelerometer noise
  double accel_bias_sigma_m_s2 = 0.5;    // m/s^2, prior 1-sigma of the accelerometer bias
  double accel_bias_walk_m_s2 = 1e-3;    // m/s^2 per sqrt(s), accelerometer bias random walk
};

struct LossOptions {
  LossType type = LossType::kNone;
  double scale = 3.0;  // in units of the residual sigma: quadratic below this, robust above (> 0)
};

struct Bound {
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
};

struct CovarianceOptions {
  bool coloured_residuals = true;  // correct the standard errors for residual autocorrelation
  double max_lag_s = 2.0;          // s, largest autocorrelation lag used by that correction (> 0)
  double min_reciprocal_condition =
      1e-14;  // DENSE_SVD fallback: eigenvalues below this ratio are dropped
};

struct IdentifiabilityOptions {
  double correlation_threshold = 0.95;  // |correlation| above this flags a pair, in (0, 1)
  double relative_error_threshold =
      0.5;  // standard error / |estimate| above this flags a parameter (> 0)
  double rank_tolerance =
      1e-9;  // eigenvalue / largest of the scaled information matrix below this is null
};

struct FitSolverOptions {
  int max_iterations = 100;            // > 0
  double function_tolerance = 1e-10;   // relative cost change that stops the solve (> 0)
  double gradient_tolerance = 1e-12;   // (> 0)
  double parameter_tolerance = 1e-10;  // (> 0)
  int threads = 1;                     // Ceres evaluation threads (>= 1)
  bool progress = true;                // one line per iteration (iteration, cost, gradient, step)
};

struct FitOptions {
  std::vector<int> free_params;  // Param indices (parameters.h); the rest stay at the prior
  WindFitOptions wind;
  BiasFitOptions biases;
  ResidualOptions residuals;
  SigmaOptions sigmas;
  ReconstructionOptions reconstruction;
  LossOptions loss;
  std::map<int, Bound> bounds;  // per Param index; merged over DefaultBounds()
  double density_kg_m3 = 0.0;   // kg/m^3; 0 = from the log metadata (density_kg_m3 or altitude_m)
  double t_start_s = -std::numeric_limits<double>::infinity();  // s, fitted window start
  double t_end_s = std::numeric_limits<double>::infinity();     // s, fitted window end
  int sample_stride = 1;                                        // use every n-th INS sample (>= 1)
  double validation_fraction =
      0.2;                  // the last part of the window held out for validation, [0, 0.9]
  SegmentOptions segments;  // airborne segments (threshold 0 = the prior's default)
  CovarianceOptions covariance;
  IdentifiabilityOptions identifiability;
  FitSolverOptions solver;
};

// Bounds that physics demands: CLalpha >= 0, CD0 >= 0, CDalpha2 >= 0, T_p > 0.
std::map<int, Bound> DefaultBounds();
// DefaultBounds() overridden by options.bounds.
Bound EffectiveBound(const FitOptions& options, int param);

// Reads the fit keys of a mapping: free, wind, biases, residuals, sigmas, reconstruction, loss,
// bounds, air, window (with sample_stride), segments, validation, covariance, identifiability, solver. Does
// not call CheckNoUnknownKeys on `node` itself (the caller owns the mapping and may hold other
// keys); it does on every sub-mapping. Unknown coefficient names list the valid names.
FitOptions ParseFitOptions(const ConfigNode& node);
// Parses a comma-separated list of coefficient names ("CL0,CLalpha,CD0"); `context` prefixes
// errors.
std::vector<int> ParseFreeList(const std::string& list, const std::string& context);

// Throws InputError (prefixed by `context`) for an out-of-range option (for options built in code).
void ValidateFitOptions(const FitOptions& options, const std::string& context);

std::string WindModelName(WindModel model);  // "fixed", "constant", "piecewise_linear"

}  // namespace aerosens::identification
