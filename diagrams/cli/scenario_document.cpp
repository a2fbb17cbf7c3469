#include "diagrams/cli/scenario_document.h"

#include <yaml-cpp/yaml.h>

#include "diagrams/config_error.h"

namespace idlearn {
namespace {

/// Appends the leaves below `node` (reached by `prefix`) to `document`.
void Flatten(const YAML::Node& node, const std::string& prefix, const std::string& source, ScenarioDocument& document) {
  const std::string where = source + ": key '" + prefix + "'";
  if (node.IsMap()) {
    for (const auto& item : node) {
      if (!item.first.IsScalar()) throw ConfigError(source + ": every key must be a name");
      const std::string key = item.first.Scalar();
      Flatten(item.second, prefix.empty() ? key : prefix + "." + key, source, document);
    }
    return;
  }
  if (prefix.empty()) {
    if (node.IsNull()) return;  // an empty document
    throw ConfigError(source + ": the top level must be a map of keys");
  }
  ScenarioEntry entry{prefix, {}, node.IsSequence(), source};
  if (node.IsScalar()) {
    entry.values.push_back(node.Scalar());
  } else if (node.IsSequence()) {
    for (const auto& item : node) {
      if (!item.IsScalar()) throw ConfigError(where + ": list entries must be single values");
      entry.values.push_back(item.Scalar());
    }
  } else {
    throw ConfigError(where + ": expected a value, got nothing");
  }
  document.entries.push_back(std::move(entry));
}

}  // namespace

ScenarioDocument ReadScenarioDocument(const std::string& yaml_text, const std::string& source,
                                      const std::vector<std::string>& overrides) {
  ScenarioDocument document;
  try {
    Flatten(YAML::Load(yaml_text), "", source, document);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": not valid YAML: " + e.what());
  }
  for (const std::string& item : overrides) {
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError("--set '" + item + "': expected key=value");
    YAML::Node value;
    try {
      value = YAML::Load(item.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw ConfigError("--set '" + item + "': value is not valid YAML: " + e.what());
    }
    const std::string key = item.substr(0, eq);
    if (value.IsMap() || value.IsNull()) {
      throw ConfigError("--set '" + item + "': key '" + key + "' needs a single value or a list");
    }
    Flatten(value, key, "--set", document);
  }
  return document;
}

}  // namespace idlearn
