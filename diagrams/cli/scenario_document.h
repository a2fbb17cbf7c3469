#pragma once
/// @file
/// The keys and values of a scenario file and its `--set` overrides, read from YAML before any schema.

#include <cstddef>
#include <string>
#include <vector>

namespace idlearn {

/// One leaf of a scenario file: a dotted key and its scalar value(s) as text.
struct ScenarioEntry {
  std::string key;                  ///< nested maps joined with '.', e.g. "gp.window_size"
  std::vector<std::string> values;  ///< one value for a scalar; the items of a list
  bool is_list = false;             ///< written as a YAML sequence
  std::string source;               ///< the file name, or "--set" for an override
  int line = 0;                     ///< line of the key in the file, counted from 1 (0: not from a file)
  /// Per value: written in quotes, so a YAML string, never a number or a boolean (missing: not quoted).
  std::vector<bool> quoted = {};

  /// Whether value `index` was written in quotes.
  bool IsQuoted(std::size_t index) const { return index < quoted.size() && quoted[index]; }
};

/// A scenario file's entries in file order, then the overrides in command-line order.
struct ScenarioDocument {
  std::vector<ScenarioEntry> entries;
};

/// Most aliases (`*name`) a scenario file may use; each may repeat only a single value, never a map or a list.
constexpr int kMaxScenarioAliasUses = 100;
/// Most text all aliases of a scenario file together may repeat [bytes].
constexpr std::size_t kMaxScenarioAliasBytes = 1 << 16;

/// Parses `yaml_text` (one YAML document: a map of nested maps whose leaves are scalars or lists of
/// scalars) named `source` in messages, then each override "key=value" (value in YAML syntax, e.g.
/// sweep.seed=[1,2]). Throws ConfigError naming the source (and the key and line where there is one) for
/// text that is not UTF-8 (naming the byte offset and line) or not YAML, more than one document, a top
/// level that is not a map (no document at all is an empty one), a leaf of another shape, a key given twice
/// (in one map, or as the same dotted key spelled two ways), aliases beyond the limits above, an explicit
/// tag, an override without '=', and the same key overridden twice. An override of a key of the file is
/// allowed: it replaces the file's value.
ScenarioDocument ReadScenarioDocument(const std::string& yaml_text, const std::string& source,
                                      const std::vector<std::string>& overrides = {});

/// Throws ConfigError prefixed by `where` if value `index` of `entry` was written in quotes: a YAML string where
/// a key takes `expected` (a number or a boolean, e.g. "a number in (0, inf)").
void RefuseQuotedValue(const ScenarioEntry& entry, std::size_t index, const std::string& expected,
                       const std::string& where);

/// Largest scenario file ReadScenarioFileText accepts [bytes].
constexpr long long kMaxScenarioFileBytes = 1 << 20;

/// The text of the scenario file `path`. Throws ConfigError naming the file if it is not a regular file
/// (a directory, a device such as /dev/zero, a pipe), is larger than kMaxScenarioFileBytes or holds only
/// white space, and a
/// ConfigError listing the provided scenarios (`provided`) if there is no such file.
std::string ReadScenarioFileText(const std::string& path, const std::string& provided);

}  // namespace idlearn
