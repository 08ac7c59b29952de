#include "core/wind/wind_profile.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "core/common/csv.h"
#include "core/common/error.h"
#include "core/config/config_node.h"
#include "core/config/option_problem.h"

namespace aerosens {

std::string WindProfileTypeName(WindProfileType type) {
  switch (type) {
    case WindProfileType::kSteady:
      return "steady";
    case WindProfileType::kLinear:
      return "linear";
    case WindProfileType::kAbrupt:
      return "abrupt";
    case WindProfileType::kSinusoidal:
      return "sinusoidal";
    case WindProfileType::kTable:
      return "table";
  }
  return "unknown";
}

namespace {

Vec3d EvaluateTable(const std::vector<WindTablePoint>& table, double t_s) {
  if (t_s <= table.front().t_s) return table.front().wind_ned;
  if (t_s >= table.back().t_s) return table.back().wind_ned;
  const auto upper = std::upper_bound(table.begin(), table.end(), t_s,
                                      [](double t, const WindTablePoint& p) { return t < p.t_s; });
  const WindTablePoint& b = *upper;
  const WindTablePoint& a = *(upper - 1);
  const double f = (t_s - a.t_s) / (b.t_s - a.t_s);
  return a.wind_ned + f * (b.wind_ned - a.wind_ned);
}

void ReadVec3(const ConfigNode& node, const std::string& key, Vec3d* out) {
  if (!node.Has(key)) return;
  std::vector<double> values;
  node.Read(key, &values);
  if (values.size() != 3) {
    node.Fail(key, "expected a list of 3 numbers [north, east, down], got " +
                       std::to_string(values.size()));
  }
  *out = Vec3d(values[0], values[1], values[2]);
}

// Reads `points: [[t_s, wn, we, wd], ...]`.
std::vector<WindTablePoint> ReadTable(const ConfigNode& node) {
  const ConfigNode points = node.Child("points");
  if (!points.IsSequence())
    points.Fail("", "expected a list of [t_s, wn_m_s, we_m_s, wd_m_s] points");
  std::vector<WindTablePoint> table;
  for (const ConfigNode& item : points.Items()) {
    if (!item.IsSequence() || item.yaml().size() != 4) {
      item.Fail("", "expected a point [t_s, wn_m_s, we_m_s, wd_m_s] of 4 numbers");
    }
    const std::vector<ConfigNode> values = item.Items();
    WindTablePoint p;
    p.t_s = values[0].AsDouble();
    p.wind_ned = Vec3d(values[1].AsDouble(), values[2].AsDouble(), values[3].AsDouble());
    if (!table.empty() && !(p.t_s > table.back().t_s)) {
      item.Fail("", "table times must be strictly increasing (" + std::to_string(p.t_s) +
                        " s follows " + std::to_string(table.back().t_s) + " s)");
    }
    table.push_back(p);
  }
  if (table.empty()) points.Fail("", "a wind table needs at least one point");
  return table;
}

}  // namespace

Vec3d EvaluateWindProfile(const WindProfileOptions& o, double t_s) {
  switch (o.type) {
    case WindProfileType::kSteady:
      return o.steady_ned;
    case WindProfileType::kLinear: {
      const double tau = std::clamp(t_s, o.linear_t_start_s, o.linear_t_end_s) - o.linear_t_start_s;
      return o.linear_start_ned + tau * o.linear_rate_ned;
    }
    case WindProfileType::kAbrupt: {
      const double s =
          1.0 / (1.0 + std::exp(-o.abrupt_steepness_1_s * (t_s - o.abrupt_t_center_s)));
      return o.abrupt_start_ned + s * o.abrupt_step_ned;
    }
    case WindProfileType::kSinusoidal: {
      const double a = o.sinusoidal_omega_rad_s * t_s + o.sinusoidal_phase_rad;
      const Vec3d shape(std::sin(a), std::cos(a), std::sin(a));
      return o.sinusoidal_mean_ned + o.sinusoidal_amplitude_ned.cwiseProduct(shape);
    }
    case WindProfileType::kTable:
      return o.table.empty() ? Vec3d::Zero() : EvaluateTable(o.table, t_s);
  }
  return Vec3d::Zero();
}

namespace {

// The profile's consistency, named by the key below wind.profile.
std::optional<OptionProblem> WindProfileProblem(const WindProfileOptions& o) {
  switch (o.type) {
    case WindProfileType::kLinear:
      if (!(o.linear_t_end_s > o.linear_t_start_s))
        return OptionProblem{"t_end_s", "the ramp needs t_end_s > t_start_s"};
      break;
    case WindProfileType::kAbrupt:
      return PositiveProblem("steepness_1_s", o.abrupt_steepness_1_s);
    case WindProfileType::kTable:
      if (o.table.empty()) return OptionProblem{"points", "a wind table needs at least one point"};
      for (std::size_t i = 1; i < o.table.size(); ++i) {
        if (!(o.table[i].t_s > o.table[i - 1].t_s)) {
          return OptionProblem{"points", "wind table times must be strictly increasing (point " +
                                             std::to_string(i) + ")"};
        }
      }
      break;
    case WindProfileType::kSteady:
    case WindProfileType::kSinusoidal:
      break;
  }
  return std::nullopt;
}

}  // namespace

void ValidateWindProfileOptions(const WindProfileOptions& o, const std::string& context) {
  if (const std::optional<OptionProblem> problem = WindProfileProblem(o))
    throw InputError((context.empty() ? std::string() : context + ": ") + problem->Describe());
}

WindProfileOptions ParseWindProfileOptions(const ConfigNode& node) {
  if (!node.IsMap()) node.Fail("", "expected a mapping with a 'type' key");
  WindProfileOptions o;
  if (!node.Has("type"))
    node.Fail("", "missing required key '" +
                      (node.key_path().empty() ? std::string("type") : node.key_path() + ".type") +
                      "'");
  std::string type;
  node.ReadChoice("type", &type, {"steady", "linear", "abrupt", "sinusoidal", "table"});
  if (type == "steady") {
    o.type = WindProfileType::kSteady;
    ReadVec3(node, "wind_ned_m_s", &o.steady_ned);
  } else if (type == "linear") {
    o.type = WindProfileType::kLinear;
    node.Read("t_start_s", &o.linear_t_start_s);
    node.Read("t_end_s", &o.linear_t_end_s);
    ReadVec3(node, "start_ned_m_s", &o.linear_start_ned);
    ReadVec3(node, "rate_ned_m_s2", &o.linear_rate_ned);
  } else if (type == "abrupt") {
    o.type = WindProfileType::kAbrupt;
    node.Read("t_center_s", &o.abrupt_t_center_s);
    node.Read("steepness_1_s", &o.abrupt_steepness_1_s);
    ReadVec3(node, "start_ned_m_s", &o.abrupt_start_ned);
    ReadVec3(node, "step_ned_m_s", &o.abrupt_step_ned);
  } else if (type == "sinusoidal") {
    o.type = WindProfileType::kSinusoidal;
    ReadVec3(node, "mean_ned_m_s", &o.sinusoidal_mean_ned);
    ReadVec3(node, "amplitude_ned_m_s", &o.sinusoidal_amplitude_ned);
    node.Read("omega_rad_s", &o.sinusoidal_omega_rad_s);
    node.ReadAngleDeg("phase_deg", &o.sinusoidal_phase_rad);
  } else {
    o.type = WindProfileType::kTable;
    o.table = ReadTable(node);
  }
  node.CheckNoUnknownKeys();
  if (const std::optional<OptionProblem> problem = WindProfileProblem(o))
    node.FailAtPath(node.Has(problem->key) ? problem->key : "t_start_s", problem->what);
  return o;
}

}  // namespace aerosens
