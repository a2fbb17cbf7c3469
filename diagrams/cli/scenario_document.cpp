#include "diagrams/cli/scenario_document.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <system_error>
#include <vector>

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
    const std::vector<YAML::Node> documents = YAML::LoadAll(yaml_text);
    if (documents.size() > 1) {
      throw ConfigError(source + ": holds " + std::to_string(documents.size()) +
                        " YAML documents (separated by '---'); a scenario file is one document");
    }
    if (!documents.empty()) Flatten(documents.front(), "", source, document);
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

std::string ReadScenarioFileText(const std::string& path, const std::string& provided) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  if (error || !fs::exists(status)) {
    throw ConfigError("'" + path + "' is neither a readable file nor a provided scenario (" + provided + ")");
  }
  if (!fs::is_regular_file(status)) {
    const char* what = fs::is_directory(status) ? "a directory" : "not a regular file (a device, pipe or socket)";
    throw ConfigError("'" + path + "' is " + what + "; a scenario is a YAML file or a provided name (" + provided +
                      ")");
  }
  const auto bytes = static_cast<long long>(fs::file_size(path, error));
  if (error) throw ConfigError("'" + path + "' cannot be read: " + error.message());
  if (bytes > kMaxScenarioFileBytes) {
    throw ConfigError("'" + path + "' is " + std::to_string(bytes) + " bytes; a scenario file may have at most " +
                      std::to_string(kMaxScenarioFileBytes) + " bytes");
  }
  std::ifstream stream(path, std::ios::binary);
  if (!stream) throw ConfigError("'" + path + "' cannot be opened for reading");
  std::string text(static_cast<std::size_t>(bytes), '\0');
  stream.read(text.data(), static_cast<std::streamsize>(bytes));
  text.resize(static_cast<std::size_t>(stream.gcount()));
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw ConfigError("'" + path + "' is empty; a scenario file holds at least `scenario: <kind>`");
  }
  return text;
}

}  // namespace idlearn
