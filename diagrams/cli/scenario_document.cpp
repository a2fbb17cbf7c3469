#include "diagrams/cli/scenario_document.h"

#include <yaml-cpp/exceptions.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <system_error>
#include <utility>
#include <vector>

#include "diagrams/cli/scenario_yaml_reader.h"
#include "diagrams/cli/utf8_text.h"
#include "diagrams/config_error.h"

namespace idlearn {
namespace {

/// Throws ConfigError (prefixed by `prefix`) if `text` is not UTF-8 text.
void RefuseNonUtf8(const std::string& text, const std::string& prefix) {
  if (const std::optional<Utf8Problem> problem = FindUtf8Problem(text)) {
    throw ConfigError(prefix + ": not UTF-8 text at " + DescribeUtf8Problem(*problem));
  }
}

std::string DocumentCount(int documents) { return std::to_string(documents) + " YAML documents (separated by '---')"; }

}  // namespace

ScenarioDocument ReadScenarioDocument(const std::string& yaml_text, const std::string& source,
                                      const std::vector<std::string>& overrides) {
  ScenarioDocument document;
  RefuseNonUtf8(yaml_text, source);
  try {
    ScenarioYamlReader::Result file = ScenarioYamlReader::Read(yaml_text, source, source);
    if (file.documents > 1) {
      throw ConfigError(source + ": holds " + DocumentCount(file.documents) + "; a scenario file is one document");
    }
    document.entries = std::move(file.entries);
  } catch (const YAML::Exception& e) {
    throw ConfigError(source + ": not valid YAML: " + e.what());
  }
  std::map<std::string, std::string> overridden;  // key -> the override that set it
  for (const std::string& item : overrides) {
    const std::string shown = "--set '" + EscapeNonAscii(item) + "'";
    RefuseNonUtf8(item, shown);
    const auto eq = item.find('=');
    if (eq == std::string::npos || eq == 0) throw ConfigError(shown + ": expected key=value");
    const std::string key = item.substr(0, eq);
    const auto [first, inserted] = overridden.emplace(key, item);
    if (!inserted) {
      throw ConfigError("--set: key '" + key + "' is overridden twice ('" + first->second + "' and '" + item +
                        "'); give each key once");
    }
    ScenarioYamlReader::Result value;
    try {
      value = ScenarioYamlReader::Read(item.substr(eq + 1), shown, "--set", key);
    } catch (const YAML::Exception& e) {
      throw ConfigError(shown + ": value is not valid YAML: " + e.what());
    }
    if (value.documents > 1) throw ConfigError(shown + ": the value holds " + DocumentCount(value.documents));
    if (value.entries.empty()) throw ConfigError(shown + ": key '" + key + "' needs a single value or a list");
    for (ScenarioEntry& entry : value.entries) document.entries.push_back(std::move(entry));
  }
  return document;
}

void RefuseQuotedValue(const ScenarioEntry& entry, std::size_t index, const std::string& expected,
                       const std::string& where) {
  if (!entry.IsQuoted(index)) return;
  const std::string& text = entry.values[index];
  throw ConfigError(where + ": expected " + expected + ", got the quoted string \"" + text +
                    "\" (quotes make a YAML string; write " + (text.empty() ? "a value" : text) + " without them)");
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
