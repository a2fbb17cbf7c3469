#pragma once
/// @file
/// The keys and values of a scenario file and its `--set` overrides, read from YAML before any schema.

#include <string>
#include <vector>

namespace idlearn {

/// One leaf of a scenario file: a dotted key and its scalar value(s) as text.
struct ScenarioEntry {
  std::string key;                  ///< nested maps joined with '.', e.g. "gp.window_size"
  std::vector<std::string> values;  ///< one value for a scalar; the items of a list
  bool is_list = false;             ///< written as a YAML sequence
  std::string source;               ///< the file name, or "--set" for an override
};

/// A scenario file's entries in file order, then the overrides in command-line order.
struct ScenarioDocument {
  std::vector<ScenarioEntry> entries;
};

/// Parses `yaml_text` (one YAML document: a map of nested maps whose leaves are scalars or lists of
/// scalars) named `source` in messages, then each override "key=value" (value in YAML syntax, e.g.
/// sweep.seed=[1,2]). Throws ConfigError for text that is not YAML, more than one document, a top level that is not a
/// map (no document at all is an empty one), a leaf of another shape, or an override without '='.
ScenarioDocument ReadScenarioDocument(const std::string& yaml_text, const std::string& source,
                                      const std::vector<std::string>& overrides = {});

/// Largest scenario file ReadScenarioFileText accepts [bytes].
constexpr long long kMaxScenarioFileBytes = 1 << 20;

/// The text of the scenario file `path`. Throws ConfigError naming the file if it is not a regular file
/// (a directory, a device such as /dev/zero, a pipe), is larger than kMaxScenarioFileBytes or holds only
/// white space, and a
/// ConfigError listing the provided scenarios (`provided`) if there is no such file.
std::string ReadScenarioFileText(const std::string& path, const std::string& provided);

}  // namespace idlearn
