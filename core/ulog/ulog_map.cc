#include "core/ulog/ulog_map.h"

#include <cmath>
#include <string>

#include "core/common/error.h"
#include "core/math/types.h"

namespace aerosens {
namespace {

std::string Where(const ConfigNode& node) {
  return node.file() + ":" + std::to_string(node.line());
}

std::vector<std::string> ReadStrings(const ConfigNode& node, const std::string& key) {
  std::vector<std::string> out;
  for (const ConfigNode& item : node.Child(key).Items()) out.push_back(item.AsString());
  return out;
}

// A source mapping: topic, multi_id, and either `field` (scalar), `fields` (vector) or
// `quaternion`.
enum class Shape { kScalar, kVector, kQuaternion };

UlogSource ParseSource(const ConfigNode& node, Shape shape) {
  if (!node.IsMap()) node.Fail("", "expected a source mapping (topic: ..., field(s): ...)");
  UlogSource s;
  s.where = Where(node);
  s.topic = node.RequireString("topic");
  if (s.topic.empty()) node.Fail("topic", "must not be empty");
  node.ReadInRange("multi_id", &s.multi_id, 0, 255);
  node.Read("time_field", &s.time_field);
  node.Read("valid_field", &s.valid_field);
  switch (shape) {
    case Shape::kScalar:
      s.fields.push_back(node.RequireString("field"));
      break;
    case Shape::kVector:
      s.fields = ReadStrings(node, "fields");
      if (s.fields.size() < 2 || s.fields.size() > 3) {
        node.Fail(
            "fields",
            "expected 3 fields (north/x, east/y, down/z; 2 for a horizontal-only wind estimate)");
      }
      break;
    case Shape::kQuaternion:
      s.fields = ReadStrings(node, "quaternion");
      if (s.fields.size() != 4) node.Fail("quaternion", "expected 4 fields [w, x, y, z]");
      break;
  }
  for (const std::string& f : s.fields) {
    if (f.empty()) node.Fail("", "a field name is empty");
  }
  node.CheckNoUnknownKeys();
  return s;
}

std::vector<UlogSource> ParseSources(const ConfigNode& node, Shape shape, bool exact_three = true) {
  std::vector<UlogSource> out;
  if (node.IsSequence()) {
    for (const ConfigNode& item : node.Items()) out.push_back(ParseSource(item, shape));
  } else {
    out.push_back(ParseSource(node, shape));
  }
  if (out.empty()) node.Fail("", "expected at least one source");
  if (shape == Shape::kVector && exact_three) {
    for (const UlogSource& s : out) {
      if (s.fields.size() != 3) throw InputError(s.where + ": expected 3 fields");
    }
  }
  return out;
}

// The one-field source of a control channel: topic, multi_id, field, time_field.
UlogSource ParseChannelSource(const ConfigNode& node) {
  UlogSource source;
  source.where = Where(node);
  source.topic = node.RequireString("topic");
  node.ReadInRange("multi_id", &source.multi_id, 0, 255);
  source.fields.push_back(node.RequireString("field"));
  node.Read("time_field", &source.time_field);
  return source;
}

UlogSurfaceChannel ParseSurface(const ConfigNode& node) {
  if (!node.IsMap()) node.Fail("", "expected a channel mapping");
  UlogSurfaceChannel c;
  c.source = ParseChannelSource(node);
  node.Read("center", &c.center);
  node.ReadPositive("half_range", &c.half_range);
  if (!node.Has("max_deflection_deg"))
    node.Fail("", "missing required key 'max_deflection_deg' (signed, degrees)");
  node.ReadAngleDeg("max_deflection_deg", &c.max_deflection_rad);
  if (!std::isfinite(c.max_deflection_rad) || std::abs(c.max_deflection_rad) > 0.5 * kPi) {
    node.Fail("max_deflection_deg", "must be within -90..90 degrees");
  }
  node.CheckNoUnknownKeys();
  return c;
}

UlogThrottleChannel ParseThrottle(const ConfigNode& node) {
  if (!node.IsMap()) node.Fail("", "expected a channel mapping");
  UlogThrottleChannel c;
  c.source = ParseChannelSource(node);
  node.Read("min", &c.min);
  node.Read("max", &c.max);
  if (!(c.max != c.min) || !std::isfinite(c.max - c.min)) node.Fail("max", "must differ from min");
  node.CheckNoUnknownKeys();
  return c;
}

UlogControlsSource ParseControlsSource(const ConfigNode& node) {
  if (!node.IsMap()) node.Fail("", "expected a controls source mapping (mixing: ..., channels)");
  UlogControlsSource c;
  c.where = Where(node);
  std::string mixing = "elevons";
  node.ReadChoice("mixing", &mixing, {"elevons", "separate"});
  c.mixing = mixing == "elevons" ? UlogMixing::kElevons : UlogMixing::kSeparate;
  auto surface = [&](const char* key) -> std::optional<UlogSurfaceChannel> {
    if (auto child = node.OptionalChild(key)) return ParseSurface(*child);
    return std::nullopt;
  };
  if (c.mixing == UlogMixing::kElevons) {
    c.left = ParseSurface(node.Child("left"));
    c.right = ParseSurface(node.Child("right"));
  } else {
    c.aileron = surface("aileron");
    c.aileron_left = surface("aileron_left");
    c.aileron_right = surface("aileron_right");
    c.elevator = ParseSurface(node.Child("elevator"));
    const bool pair = c.aileron_left.has_value() && c.aileron_right.has_value();
    if (c.aileron.has_value() == pair ||
        c.aileron_left.has_value() != c.aileron_right.has_value()) {
      node.Fail(
          "",
          "mixing 'separate' needs either 'aileron' or both 'aileron_left' and 'aileron_right'");
    }
  }
  c.throttle = ParseThrottle(node.Child("throttle"));
  node.CheckNoUnknownKeys();
  return c;
}

void ReadRequired(const ConfigNode& node, bool* required) { node.Read("required", required); }

}  // namespace

UlogMap ParseUlogMap(const ConfigNode& node) {
  UlogMap map;
  map.origin = node.file();
  node.CheckFormatVersion(1, "ULog map");
  node.Read("name", &map.name);
  if (auto ins = node.OptionalChild("ins")) {
    map.ins.present = true;
    ReadRequired(*ins, &map.ins.required);
    std::string base = "rates";
    ins->ReadChoice("time_base", &base, {"rates", "attitude", "specific_force"});
    map.ins.time_base = base == "rates"      ? UlogInsTimeBase::kRates
                        : base == "attitude" ? UlogInsTimeBase::kAttitude
                                             : UlogInsTimeBase::kSpecificForce;
    map.ins.rates = ParseSources(ins->Child("rates"), Shape::kVector);
    map.ins.specific_force = ParseSources(ins->Child("specific_force"), Shape::kVector);
    map.ins.attitude = ParseSources(ins->Child("attitude"), Shape::kQuaternion);
    ins->CheckNoUnknownKeys();
  }
  auto stream = [&](const char* key, Shape shape, bool exact_three, UlogMap::Stream* out) {
    if (auto n = node.OptionalChild(key)) {
      out->present = true;
      ReadRequired(*n, &out->required);
      std::string choose = "first";
      n->ReadChoice("choose", &choose, {"first", "densest"});
      out->choose = choose == "densest" ? UlogChoose::kDensest : UlogChoose::kFirst;
      out->sources = ParseSources(n->Child("sources"), shape, exact_three);
      n->CheckNoUnknownKeys();
    }
  };
  stream("gnss", Shape::kVector, true, &map.gnss);
  stream("airspeed", Shape::kScalar, true, &map.airspeed);
  stream("wind", Shape::kVector, false, &map.wind);
  stream("flight_state", Shape::kScalar, true, &map.flight_state);
  if (auto n = node.OptionalChild("controls")) {
    map.controls.present = true;
    ReadRequired(*n, &map.controls.required);
    const ConfigNode sources = n->Child("sources");
    if (sources.IsSequence()) {
      for (const ConfigNode& item : sources.Items())
        map.controls.sources.push_back(ParseControlsSource(item));
    } else {
      map.controls.sources.push_back(ParseControlsSource(sources));
    }
    if (map.controls.sources.empty()) n->Fail("sources", "expected at least one source");
    n->CheckNoUnknownKeys();
  }
  if (auto n = node.OptionalChild("air_data")) {
    map.air_data.present = true;
    ReadRequired(*n, &map.air_data.required);
    if (auto a = n->OptionalChild("altitude"))
      map.air_data.altitude = ParseSources(*a, Shape::kScalar);
    if (auto d = n->OptionalChild("density"))
      map.air_data.density = ParseSources(*d, Shape::kScalar);
    if (map.air_data.altitude.empty() && map.air_data.density.empty()) {
      n->Fail("", "expected 'altitude' and/or 'density' sources");
    }
    n->CheckNoUnknownKeys();
  }
  node.CheckNoUnknownKeys();
  return map;
}

UlogMap LoadUlogMap(const std::filesystem::path& path) {
  return ParseUlogMap(ConfigNode::LoadFile(path));
}

UlogMap DefaultUlogMap() {
  return ParseUlogMap(ConfigNode::LoadString(std::string(DefaultUlogMapYaml()),
                                             "built-in " + std::string(kDefaultUlogMapPath)));
}

}  // namespace aerosens
