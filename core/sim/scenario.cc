#include "core/sim/scenario.h"

#include <cmath>
#include <optional>
#include <string>

#include "core/common/csv.h"
#include "core/common/error.h"
#include "core/config/config_node.h"
#include "core/sensors/sensors.h"

namespace aerosens {
namespace {

constexpr double kMaxDtS = 0.02;

// `key` is either a path to a file of the schema (relative to the scenario) or an inline mapping.
template <typename Parse, typename Load>
auto ReadPathOrInline(const ConfigNode& node, const std::string& key, Parse parse, Load load) {
  const ConfigNode child = node.Child(key);
  if (child.IsMap()) return parse(child);
  if (!child.IsScalar()) node.Fail(key, "expected a file path or an inline mapping");
  const std::filesystem::path path = node.ResolveFilePath(key, child.AsString());
  // Named here, at the scenario's line that refers to the file.
  if (!std::filesystem::exists(path)) node.Fail(key, "file not found: " + path.string());
  return load(path);
}

std::string OptionalPath(const ConfigNode& node, const std::string& key) {
  if (!node.Has(key)) return "";
  const std::string value = node.RequireString(key);
  const std::filesystem::path path = node.ResolveFilePath(key, value);
  if (!std::filesystem::exists(path)) node.Fail(key, "file not found: " + path.string());
  return path.string();
}

}  // namespace

void ValidateSimOptions(const SimOptions& o, const std::string& context) {
  const auto fail = [&](const std::string& what) { throw InputError(context + ": " + what); };
  if (!(o.duration_s > 0.0) || !std::isfinite(o.duration_s)) fail("duration_s must be > 0");
  if (!(o.dt_s > 0.0) || o.dt_s > kMaxDtS) fail("dt_s must be in (0, 0.02] s");
  if (o.duration_s / o.dt_s > 1e9) fail("duration_s / dt_s exceeds 1e9 steps");
  if (!(o.airspeed_m_s > 0.0) || !std::isfinite(o.airspeed_m_s)) fail("airspeed_m_s must be > 0");
  if (!(o.altitude_m > 0.0) || o.altitude_m >= 11000.0) fail("altitude_m must be in (0, 11000) m");
  if (!std::isfinite(o.heading_rad)) fail("heading_deg must be finite");
}

Scenario ParseScenario(const ConfigNode& node) {
  Scenario s;
  node.CheckFormatVersion(kScenarioFormatVersion, "scenario");
  s.name = node.RequireString("name");
  if (s.name.empty()) node.Fail("name", "must not be empty");
  std::string description;
  node.Read("description", &description);

  s.truth_aircraft = ReadPathOrInline(
      node, "aircraft", [](const ConfigNode& n) { return ParseAircraft(n); },
      [](const std::filesystem::path& p) { return LoadAircraft(p); });
  s.sensors = ReadPathOrInline(
      node, "sensors", [](const ConfigNode& n) { return ParseSensorOptions(n); },
      [](const std::filesystem::path& p) { return LoadSensorOptions(p); });
  s.estimator_config = OptionalPath(node, "estimator");
  s.estimator_aircraft = OptionalPath(node, "estimator_aircraft");

  std::optional<ConfigNode> integrator;  // sim.integrator, when given
  if (auto sim = node.OptionalChild("sim")) {
    if (!sim->IsMap()) sim->Fail("", "expected a mapping");
    sim->ReadPositive("duration_s", &s.sim.duration_s);
    sim->ReadInRange("dt_s", &s.sim.dt_s, 1e-6, kMaxDtS);
    sim->ReadPositive("airspeed_m_s", &s.sim.airspeed_m_s);
    sim->ReadInRange("altitude_m", &s.sim.altitude_m, 1.0, 10999.0);
    sim->ReadAngleDeg("heading_deg", &s.sim.heading_rad);
    sim->ReadInRange("metrics_start_s", &s.sim.metrics_start_s, 0.0, 1e9);
    integrator = sim->OptionalChild("integrator");
    if (integrator) s.sim.integrator = ParseIntegratorOptions(*integrator);
    sim->CheckNoUnknownKeys();
    if (s.sim.metrics_start_s >= s.sim.duration_s)
      sim->Fail("metrics_start_s",
                "must be less than duration_s (" + FormatDouble(s.sim.duration_s) + " s)");
    if (s.sim.duration_s / s.sim.dt_s > 1e9)
      sim->Fail("duration_s", "more than 1e9 integration steps");
  }

  // Sensor rates must divide the simulation rate. Checked here, where the scenario's file and line
  // are known; SensorSuite checks again for configurations changed after parsing (sweep factors).
  try {
    SensorDivisor(s.sensors.ins.rate_hz, s.sim.dt_s, "sensors.ins.rate_hz");
    SensorDivisor(s.sensors.gnss.rate_hz, s.sim.dt_s, "sensors.gnss.rate_hz");
    SensorDivisor(s.sensors.airspeed.rate_hz, s.sim.dt_s, "sensors.airspeed.rate_hz");
    if (s.sensors.vanes.enabled)
      SensorDivisor(s.sensors.vanes.rate_hz, s.sim.dt_s, "sensors.vanes.rate_hz");
  } catch (const InputError& e) {
    node.Fail("sensors",
              std::string(e.what()) + " (sim.dt_s = " + FormatDouble(s.sim.dt_s) + " s)");
  }

  // An explicit multirate step must fit the sample grid of this scenario's sensors: checked here
  // too, at the key's line; the simulator plans again for options changed after parsing.
  if (integrator && integrator->Has("step_s")) {
    const std::string problem = IntegratorStepProblem(
        s.sim.integrator, s.sim.dt_s, std::llround(s.sim.duration_s / s.sim.dt_s), s.sensors);
    if (!problem.empty()) integrator->Fail("step_s", problem);
  }

  const ConfigNode wind = node.Child("wind");
  if (!wind.IsMap()) wind.Fail("", "expected a mapping with 'profile' and optional 'turbulence'");
  s.wind = ParseWindOptions(wind);

  if (auto ap = node.OptionalChild("autopilot")) {
    if (!ap->IsMap()) ap->Fail("", "expected a mapping");
    s.autopilot = ParseAutopilotOptions(*ap);
  }
  if (auto man = node.OptionalChild("maneuvers")) s.maneuvers = ParseManeuverOptions(*man);
  for (const Maneuver& m : s.maneuvers.items) {
    if (m.start_s >= s.sim.duration_s)
      node.Fail("maneuvers",
                "a maneuver starts after the end of the run (start_s >= sim.duration_s)");
  }

  node.CheckNoUnknownKeys();
  return s;
}

Scenario LoadScenario(const std::filesystem::path& path) {
  Scenario s = ParseScenario(ConfigNode::LoadFile(path));
  s.source = path;
  return s;
}

}  // namespace aerosens
