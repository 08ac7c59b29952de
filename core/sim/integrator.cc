#include "core/sim/integrator.h"

#include <cmath>
#include <optional>

#include "core/common/csv.h"
#include "core/common/error.h"
#include "core/config/config_node.h"

namespace aerosens {
namespace {

constexpr std::int64_t kDefaultSubsteps = 2;

// Why a rigid-body step of `substeps` samples does not fit the sample grid, or "" when it does:
// every sensor sample and the last sample of the run must fall on a step boundary.
std::string GridMismatch(std::int64_t substeps, double dt_s, std::int64_t num_steps,
                         const SensorOptions& s) {
  const auto off_grid = [&](double rate_hz, const char* key) -> std::string {
    const std::int64_t divisor = SensorDivisor(rate_hz, dt_s, key);
    if (divisor % substeps == 0) return "";
    return std::string(key) + " = " + FormatDouble(rate_hz) + " Hz samples every " +
           std::to_string(divisor) + " sim steps, not a multiple of " + std::to_string(substeps);
  };
  for (const std::string& why :
       {off_grid(s.ins.rate_hz, "sensors.ins.rate_hz"),
        off_grid(s.gnss.rate_hz, "sensors.gnss.rate_hz"),
        off_grid(s.airspeed.rate_hz, "sensors.airspeed.rate_hz"),
        s.vanes.enabled ? off_grid(s.vanes.rate_hz, "sensors.vanes.rate_hz") : std::string()}) {
    if (!why.empty()) return why;
  }
  if (std::llround(s.gnss.timestamp_jitter_s / dt_s) > 0)
    return "sensors.gnss.timestamp_jitter_s > 0 samples GNSS between steps";
  if (num_steps % substeps != 0) {
    return "the run's " + std::to_string(num_steps) + " sim steps are not a multiple of " +
           std::to_string(substeps);
  }
  return "";
}

}  // namespace

std::string IntegratorMethodName(IntegratorMethod method) {
  return method == IntegratorMethod::kRk4Multirate ? "rk4_multirate" : "rk4_fixed";
}

IntegratorOptions ParseIntegratorOptions(const ConfigNode& node) {
  if (!node.IsMap()) node.Fail("", "expected a mapping with 'method' and optional 'step_s'");
  IntegratorOptions o;
  std::string method = IntegratorMethodName(o.method);
  node.ReadChoice("method", &method, {"rk4_multirate", "rk4_fixed"});
  o.method =
      method == "rk4_multirate" ? IntegratorMethod::kRk4Multirate : IntegratorMethod::kRk4Fixed;
  if (node.Has("step_s")) {
    if (o.method == IntegratorMethod::kRk4Fixed)
      node.Fail("step_s", "rk4_fixed steps at sim.dt_s; step_s is for rk4_multirate");
    node.ReadInRange("step_s", &o.step_s, 1e-6, kMaxIntegratorStepS);
  }
  node.CheckNoUnknownKeys();
  return o;
}

std::string IntegratorStepProblem(const IntegratorOptions& options, double dt_s,
                                  std::int64_t num_steps, const SensorOptions& sensors) {
  if (options.step_s == 0.0) return "";
  if (options.method == IntegratorMethod::kRk4Fixed)
    return "rk4_fixed steps at sim.dt_s; step_s is for rk4_multirate";
  if (!(options.step_s > 0.0 && options.step_s <= kMaxIntegratorStepS))
    return "must be in (0, " + FormatDouble(kMaxIntegratorStepS) + "] s";
  const double ratio = options.step_s / dt_s;
  const std::int64_t substeps = std::llround(ratio);
  if (substeps < 2 || substeps % 2 != 0 ||
      std::abs(ratio - static_cast<double>(substeps)) > 1e-9 * static_cast<double>(substeps)) {
    return FormatDouble(options.step_s) +
           " s is not an even multiple of sim.dt_s = " + FormatDouble(dt_s) +
           " s (the RK4 stages take the wind at the samples t, t + step_s / 2 " + "and t + step_s)";
  }
  const std::string why = GridMismatch(substeps, dt_s, num_steps, sensors);
  if (!why.empty()) return FormatDouble(options.step_s) + " s does not fit the sample grid: " + why;
  return "";
}

IntegrationPlan PlanIntegration(const IntegratorOptions& options, double dt_s,
                                std::int64_t num_steps, const SensorOptions& sensors,
                                const std::string& context) {
  const std::string problem = IntegratorStepProblem(options, dt_s, num_steps, sensors);
  if (!problem.empty()) throw InputError(context + ": key 'sim.integrator.step_s': " + problem);
  IntegrationPlan plan;
  plan.step_s = dt_s;
  if (options.method == IntegratorMethod::kRk4Fixed) return plan;
  std::int64_t substeps = kDefaultSubsteps;
  if (options.step_s != 0.0) {
    substeps = std::llround(options.step_s / dt_s);
  } else if (!GridMismatch(substeps, dt_s, num_steps, sensors).empty() ||
             static_cast<double>(substeps) * dt_s > kMaxIntegratorStepS) {
    return plan;  // the default falls back to rk4_fixed
  }
  plan.method = IntegratorMethod::kRk4Multirate;
  plan.substeps = substeps;
  plan.step_s = static_cast<double>(substeps) * dt_s;
  return plan;
}

}  // namespace aerosens
