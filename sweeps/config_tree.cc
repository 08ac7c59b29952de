#include "sweeps/config_tree.h"

#include <memory>
#include <vector>

#include "core/common/csv.h"
#include "core/common/error.h"
#include "core/common/read_file.h"
#include "core/config/config_node.h"

namespace aerosens::sweeps {
namespace {

struct Step {
  std::string key;
  std::optional<std::size_t> index;
};

std::vector<Step> SplitPath(const std::string& path, const std::string& origin) {
  std::vector<Step> steps;
  std::size_t start = 0;
  while (start <= path.size()) {
    const std::size_t dot = path.find('.', start);
    std::string part =
        path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    Step step;
    const std::size_t bracket = part.find('[');
    if (bracket != std::string::npos) {
      if (part.back() != ']')
        throw InputError(origin + ": key path '" + path + "': expected key[index]");
      const auto index =
          ParseInt64(std::string_view(part).substr(bracket + 1, part.size() - bracket - 2));
      if (!index || *index < 0)
        throw InputError(origin + ": key path '" + path + "': bad list index");
      step.index = static_cast<std::size_t>(*index);
      part = part.substr(0, bracket);
    }
    if (part.empty()) throw InputError(origin + ": key path '" + path + "': empty key");
    step.key = part;
    steps.push_back(step);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return steps;
}

std::string KeysOf(const YAML::Node& map) {
  std::string keys;
  for (const auto& kv : map) keys += (keys.empty() ? "" : ", ") + kv.first.as<std::string>();
  return keys.empty() ? "(none)" : keys;
}

double ToNumber(const YAML::Node& node, const std::string& path, const std::string& origin) {
  if (node.IsScalar()) {
    if (auto v = ParseDouble(node.Scalar())) return *v;
    try {
      return node.as<double>();
    } catch (const YAML::Exception&) {
    }
  }
  throw InputError(origin + ": key path '" + path + "' is not a number" +
                   (node.IsScalar() ? " ('" + node.Scalar() + "')"
                    : node.IsMap()  ? " (a mapping with keys " + KeysOf(node) + ")"
                                    : " (a list)"));
}

}  // namespace

ConfigText LoadConfigText(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw InputError(path.string() + ": file not found");
  if (std::filesystem::is_directory(path))
    throw InputError(path.string() + ": is a directory; expected a YAML file");
  ConfigText config{path, ReadFileText(path)};
  try {
    const YAML::Node root = YAML::Load(config.text);
    if (!root.IsMap())
      throw InputError(path.string() + ":1: expected a YAML mapping at the top level");
    ConfigNode::CheckNoDuplicateKeys(root, path.string());
    return config;
  } catch (const YAML::ParserException& e) {
    throw InputError(path.string() + ":" + std::to_string(e.mark.line + 1) +
                     ": YAML syntax error: " + e.msg);
  }
}

YAML::Node ConfigText::Parse() const { return YAML::Load(text); }

YAML::Node LoadTree(const std::filesystem::path& path) { return LoadConfigText(path).Parse(); }

ScenarioText LoadScenarioText(const std::filesystem::path& path) {
  ScenarioText s;
  s.scenario = LoadConfigText(path);
  const YAML::Node root = s.scenario.Parse();
  const ConfigNode scenario(root, std::make_shared<const std::string>(path.string()), "");
  for (const char* key : {"aircraft", "sensors"}) {
    const YAML::Node child = root[key];
    if (child.IsDefined() && child.IsScalar()) {
      const std::filesystem::path file = scenario.ResolveFilePath(key, child.Scalar());
      if (!std::filesystem::exists(file)) scenario.Fail(key, "file not found: " + file.string());
      s.included[key] = LoadConfigText(file);
    }
  }
  return s;
}

YAML::Node ScenarioText::Tree() const {
  YAML::Node root = scenario.Parse();
  for (const auto& [key, config] : included) root[key] = config.Parse();
  return root;
}

ConfigNode ScenarioText::Node(const YAML::Node& tree) const {
  ConfigNode node(tree, std::make_shared<const std::string>(scenario.file.string()), "");
  for (const auto& [key, config] : included) {
    node.Substitute(
        key, ConfigNode(tree[key], std::make_shared<const std::string>(config.file.string()), ""));
  }
  return node;
}

YAML::Node LoadScenarioTree(const std::filesystem::path& path) {
  return LoadScenarioText(path).Tree();
}

std::optional<double> GetNumber(const YAML::Node& root, const std::string& path,
                                const std::string& origin) {
  YAML::Node node = YAML::Clone(root);
  const std::vector<Step> steps = SplitPath(path, origin);
  std::string walked;
  for (const Step& step : steps) {
    walked += (walked.empty() ? "" : ".") + step.key;
    if (!node.IsMap())
      throw InputError(origin + ": key path '" + path + "': '" + walked +
                       "' is inside a non-mapping");
    YAML::Node next = node[step.key];
    if (!next.IsDefined() || next.IsNull()) return std::nullopt;
    if (step.index) {
      if (!next.IsSequence())
        throw InputError(origin + ": key path '" + path + "': '" + walked + "' is not a list");
      if (*step.index >= next.size()) {
        throw InputError(origin + ": key path '" + path + "': '" + walked + "' has " +
                         std::to_string(next.size()) + " elements");
      }
      next.reset(next[*step.index]);
    }
    node.reset(next);
  }
  return ToNumber(node, path, origin);
}

void SetNumber(YAML::Node root, const std::string& path, double value, const std::string& origin) {
  const std::vector<Step> steps = SplitPath(path, origin);
  YAML::Node node = root;
  std::string walked;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const Step& step = steps[i];
    walked += (walked.empty() ? "" : ".") + step.key;
    if (!node.IsMap()) {
      throw InputError(origin + ": key path '" + path + "': '" + walked +
                       "' is inside a value that is not a mapping");
    }
    const bool last = i + 1 == steps.size();
    YAML::Node next = node[step.key];
    if (step.index) {
      if (!next.IsDefined() || !next.IsSequence()) {
        throw InputError(origin + ": key path '" + path + "': '" + walked +
                         "' is not a list in the config");
      }
      if (*step.index >= next.size()) {
        throw InputError(origin + ": key path '" + path + "': '" + walked + "' has " +
                         std::to_string(next.size()) + " elements");
      }
      YAML::Node element = next[*step.index];
      if (last) {
        ToNumber(element, path, origin);
        element = FormatDouble(value);
        return;
      }
      node.reset(element);
      continue;
    }
    if (last) {
      if (next.IsDefined() && !next.IsNull()) ToNumber(next, path, origin);
      node[step.key] = FormatDouble(value);
      return;
    }
    if (!next.IsDefined() || next.IsNull()) {
      node[step.key] = YAML::Node(YAML::NodeType::Map);
      next.reset(node[step.key]);
    }
    node.reset(next);
  }
}

namespace {
void CollectNumberPaths(const YAML::Node& node, const std::string& path,
                        std::vector<std::string>* out) {
  if (node.IsMap()) {
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) continue;
      const std::string& key = kv.first.Scalar();
      CollectNumberPaths(kv.second, path.empty() ? key : path + "." + key, out);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i)
      CollectNumberPaths(node[i], path + "[" + std::to_string(i) + "]", out);
  } else if (node.IsScalar() && ParseDouble(node.Scalar())) {
    out->push_back(path);
  }
}
}  // namespace

std::vector<std::string> NumberPaths(const YAML::Node& root) {
  std::vector<std::string> paths;
  CollectNumberPaths(root, "", &paths);
  return paths;
}

std::string CanonicalText(const YAML::Node& node) {
  YAML::Emitter out;
  out.SetMapFormat(YAML::Flow);
  out.SetSeqFormat(YAML::Flow);
  out << node;
  return out.c_str();
}

}  // namespace aerosens::sweeps
