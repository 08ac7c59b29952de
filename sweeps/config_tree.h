// Config files as editable YAML trees, so that a sweep can set any numeric value by key path and
// then hand the tree to the normal strict parser (ParseScenario, ParseEstimatorOptions,
// ParseAircraft): validation is the same as for a file a user wrote.
//
// Key paths are dot-separated mapping keys; a list element is `key[i]` (0-based): e.g.
// `sensors.ins.accel_noise_m_s2`, `wind.profile.wind_ned_m_s[2]`.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace aerosens {
class ConfigNode;
}

namespace aerosens::sweeps {

// Loads a YAML mapping (InputError naming the file on a syntax error or a missing file).
YAML::Node LoadTree(const std::filesystem::path& path);
// Loads a scenario file and replaces its `aircraft:` and `sensors:` path values by the mappings of
// the files they name (relative to the scenario), so that every value is reachable by a key path.
YAML::Node LoadScenarioTree(const std::filesystem::path& path);

// One config file's text, kept so that every edited copy is parsed afresh: YAML::Clone sets every
// node's mark to line 1, so the strict parser's messages about a copy would all point at line 1
// instead of at the bad value.
struct ConfigText {
  std::filesystem::path file;
  std::string text;
  // A new tree of the text, every node at its line in `file`.
  YAML::Node Parse() const;
};
// Reads a YAML mapping with the checks of LoadTree.
ConfigText LoadConfigText(const std::filesystem::path& path);

// A scenario file and the files its `aircraft:` and `sensors:` name.
struct ScenarioText {
  ConfigText scenario;
  std::map<std::string, ConfigText> included;  // "aircraft", "sensors" -> file (when a path)
  // The scenario tree with the included files' mappings inlined (as LoadScenarioTree).
  YAML::Node Tree() const;
  // `tree` (from Tree(), edited or not) for the strict parser: errors inside an inlined mapping
  // name the included file, its line and its own key path; errors elsewhere the scenario's.
  ConfigNode Node(const YAML::Node& tree) const;
};
ScenarioText LoadScenarioText(const std::filesystem::path& path);

// The number at `path`; std::nullopt when the path does not exist. InputError (naming `origin` and
// the path) when it exists but is not a number, or when a step of the path is not a mapping / list.
std::optional<double> GetNumber(const YAML::Node& root, const std::string& path,
                                const std::string& origin);
// Sets the number at `path` in place. Missing mapping keys are created (the strict parser then
// rejects a key it does not know, listing the valid ones); a list index must exist. InputError when
// an existing node on the path is not a number (or not a mapping / list where one is needed).
void SetNumber(YAML::Node root, const std::string& path, double value, const std::string& origin);

// The key path of every number in a tree, for suggestions ("wind.profile.wind_ned_m_s[2]").
std::vector<std::string> NumberPaths(const YAML::Node& root);

// Canonical text of a tree (comments and formatting dropped), for hashing and de-duplication.
std::string CanonicalText(const YAML::Node& node);

}  // namespace aerosens::sweeps
