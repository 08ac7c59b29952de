// How the simulator integrates the truth dynamics (docs/simulator.md, "Integration"): the scenario
// key `sim.integrator` and the plan a run follows.
//
//   rk4_multirate (default)  the rigid body and the autopilot step at step_s = m sim.dt_s (m even,
//                            default 2: 2 ms at the default 1 kHz); the wind field (profile and every
//                            Dryden draw) is still sampled at every sim.dt_s, and the RK4 stages take
//                            the wind at the samples t, t + step_s / 2 and t + step_s; sensors and
//                            log sample the state on the step grid.
//   rk4_fixed                the scheme before: RK4 at sim.dt_s with the wind linear between the two
//                            samples of a step and the autopilot at every sample.
//
// Both sample the same wind field for a given seed. rk4_multirate needs every sensor sample on its
// step grid (every sensor period and the run a multiple of step_s, no GNSS timestamp jitter): when
// step_s is given and the grid does not allow it, that is an InputError; when step_s is left to its
// default and the grid does not allow it (a sweep factor that sets jitter or an odd sensor rate), the
// run falls back to rk4_fixed, which every grid allows.
#pragma once

#include <cstdint>
#include <string>

#include "core/sensors/sensors.h"

namespace aerosens {

class ConfigNode;

enum class IntegratorMethod { kRk4Multirate, kRk4Fixed };

// "rk4_multirate" or "rk4_fixed".
std::string IntegratorMethodName(IntegratorMethod method);

// Largest rigid-body step of rk4_multirate, s.
inline constexpr double kMaxIntegratorStepS = 0.01;

struct IntegratorOptions {
  IntegratorMethod method = IntegratorMethod::kRk4Multirate;
  // s, rk4_multirate only: an even multiple of sim.dt_s, <= kMaxIntegratorStepS; 0 = the default
  // (2 sim.dt_s, or rk4_fixed where the sample grid does not allow it).
  double step_s = 0.0;
};

// Reads a `sim.integrator` mapping: method (rk4_multirate, rk4_fixed), step_s (rk4_multirate only).
IntegratorOptions ParseIntegratorOptions(const ConfigNode& node);

// What a run does: `substeps` samples of sim.dt_s per rigid-body step (1 for rk4_fixed).
struct IntegrationPlan {
  IntegratorMethod method = IntegratorMethod::kRk4Fixed;
  std::int64_t substeps = 1;
  double step_s = 0.0;  // substeps * dt_s
};

// Why an explicit options.step_s cannot be planned for a run of `num_steps` samples of `dt_s` with
// `sensors` (out of range, not an even multiple of dt_s, off the sample grid), or "" when it can or
// is not given.
std::string IntegratorStepProblem(const IntegratorOptions& options, double dt_s,
                                  std::int64_t num_steps, const SensorOptions& sensors);

// The plan for a run of `num_steps` samples of `dt_s` with `sensors`. InputError (prefixed by
// `context`, naming the key) when IntegratorStepProblem finds one.
IntegrationPlan PlanIntegration(const IntegratorOptions& options, double dt_s,
                                std::int64_t num_steps, const SensorOptions& sensors,
                                const std::string& context);

}  // namespace aerosens
