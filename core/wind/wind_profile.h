// Deterministic wind profiles W_profile(t): the four scenarios of docs/method.md §5 plus a
// piecewise-linear table. Wind is the velocity of the air over the ground in NED axes (north, east,
// down), m/s; a negative down component is an updraft. Time t is in seconds from the start of the
// run.
//
//   steady      W = wind_ned
//   linear      W = start_ned + rate_ned (clamp(t, t_start, t_end) - t_start)
//   abrupt      W = start_ned + step_ned s(t),  s(t) = 1 / (1 + exp(-steepness (t - t_center)))
//   sinusoidal  W = mean_ned + amplitude_ned .* [sin(a), cos(a), sin(a)],  a = omega t + phase
//   table       linear interpolation between [t, wn, we, wd] points, constant outside their range
//
// Every number is a config value; the defaults are docs/method.md §5's (docs/wind-model.md lists the
// keys).
#pragma once

#include <string>
#include <vector>

#include "core/math/types.h"

namespace aerosens {

class ConfigNode;

enum class WindProfileType { kSteady, kLinear, kAbrupt, kSinusoidal, kTable };

// "steady", "linear", "abrupt", "sinusoidal" or "table".
std::string WindProfileTypeName(WindProfileType type);

struct WindTablePoint {
  double t_s = 0.0;                // s
  Vec3d wind_ned = Vec3d::Zero();  // m/s
};

struct WindProfileOptions {
  WindProfileType type = WindProfileType::kSteady;

  // steady
  Vec3d steady_ned{5.0, 5.0, -1.0};  // m/s

  // linear ramp, constant outside [t_start, t_end]
  double linear_t_start_s = 30.0;          // s
  double linear_t_end_s = 60.0;            // s, > linear_t_start_s
  Vec3d linear_start_ned{2.0, 2.0, -1.0};  // m/s, wind before t_start
  Vec3d linear_rate_ned{0.2, 0.1, -0.05};  // m/s^2, slope during the ramp

  // abrupt (logistic step)
  double abrupt_t_center_s = 35.0;         // s
  double abrupt_steepness_1_s = 0.7;       // 1/s, > 0
  Vec3d abrupt_start_ned{2.0, 2.0, -1.0};  // m/s, wind long before the step
  Vec3d abrupt_step_ned{5.0, 5.0, -1.0};   // m/s, change across the step

  // sinusoidal: north uses sin, east cos, down sin of the same angle
  Vec3d sinusoidal_mean_ned{5.0, 5.0, -1.0};      // m/s
  Vec3d sinusoidal_amplitude_ned{2.0, 2.0, 0.5};  // m/s
  double sinusoidal_omega_rad_s = 0.1;            // rad/s
  double sinusoidal_phase_rad = 0.0;              // rad (config key phase_deg, docs/method.md phi0)

  // table: at least one point, times strictly increasing
  std::vector<WindTablePoint> table;
};

// Profile wind in NED (m/s) at time t_s (s).
Vec3d EvaluateWindProfile(const WindProfileOptions& options, double t_s);

// Reads a `profile:` mapping. `type` is required; only the keys of that type are accepted
// (docs/wind-model.md). Errors are InputErrors naming file:line and the key path.
WindProfileOptions ParseWindProfileOptions(const ConfigNode& node);

// Throws InputError "<context>: <key>: <what>" if the options are inconsistent (for options built
// in code); the parser reports the same problem at the key's line.
void ValidateWindProfileOptions(const WindProfileOptions& options, const std::string& context);

}  // namespace aerosens
