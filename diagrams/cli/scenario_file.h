#pragma once
/// @file
/// A scenario file of one scenario kind: its base configuration, its sweep and how to run it.

#include <cmath>
#include <string>
#include <vector>

#include "diagrams/cli/scenario_document.h"
#include "diagrams/config_error.h"
#include "diagrams/config_schema.h"
#include "diagrams/config_values.h"

namespace idlearn {

/// One axis of a sweep: a configuration key and the values it takes (validated text).
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
};

/// The file-level keys every scenario file may set besides its kind's configuration keys.
inline const std::vector<std::string>& FileLevelKeys() {
  static const std::vector<std::string> keys = {"name", "scenario", "threads"};
  return keys;
}

/// A scenario file applied to the schema of its kind.
template <class Config>
struct ScenarioFile {
  std::string name = "scenario";  ///< label used in reports and as the default output folder
  std::string scenario;           ///< the scenario kind, e.g. "planar"
  int threads = 0;                ///< worker threads; 0 = one per hardware thread
  Config base;                    ///< every run starts from these values
  /// Every combination of the axes' values is one run; the first axis is the outermost loop. An axis
  /// set again (e.g. by --set) keeps its place and takes the new values.
  std::vector<SweepAxis> sweep;
};

/// The configurations of all runs of `file`: the Cartesian product of its sweep axes, first axis
/// outermost; one run (the base) if there is no axis.
template <class Config>
std::vector<Config> ExpandSweep(const ConfigSchema<Config>& schema, const ScenarioFile<Config>& file) {
  std::vector<Config> runs{file.base};
  for (const SweepAxis& axis : file.sweep) {
    const ConfigKey<Config>* key = schema.Find(axis.key);
    if (key == nullptr) throw ConfigError("unknown sweep axis 'sweep." + axis.key + "'");
    std::vector<Config> expanded;
    expanded.reserve(runs.size() * axis.values.size());
    for (const Config& run : runs) {
      for (const std::string& value : axis.values) {
        expanded.push_back(run);
        key->set(expanded.back(), value, "sweep." + axis.key);
      }
    }
    runs = std::move(expanded);
  }
  return runs;
}

/// Applies `document` to `schema`: file-level keys (name, scenario, threads), `sweep.<key>` lists and the
/// kind's keys. Throws ConfigError naming the source and key for an unknown key (listing the valid
/// ones), a list where one value belongs, a value of the wrong type or out of range, an invalid sweep
/// entry (naming its position), and for a combination of values the schema's cross-checks reject, in
/// the base or in any run of the sweep.
template <class Config>
ScenarioFile<Config> ApplyScenarioDocument(const ConfigSchema<Config>& schema, const ScenarioDocument& document,
                                           const std::string& source) {
  ScenarioFile<Config> file;
  auto valid_keys = [&schema] {
    std::string list;
    for (const std::string& key : FileLevelKeys()) list += (list.empty() ? "" : ", ") + key;
    for (const std::string& key : schema.KeyNames()) list += ", " + key;
    return list + "; and sweep.<key>, a list of values of any key after threads (e.g. sweep." +
           schema.keys().front().key + ")";
  };
  std::string sweep_axes;
  for (const ConfigKey<Config>& key : schema.keys()) {
    if (key.list_size == 0) sweep_axes += (sweep_axes.empty() ? "sweep." : ", sweep.") + key.key;
  }
  for (const ScenarioEntry& entry : document.entries) {
    const std::string where = entry.source + ": key '" + entry.key + "'";
    const bool sweep = entry.key.rfind("sweep.", 0) == 0;
    const ConfigKey<Config>* list_key = sweep ? nullptr : schema.Find(entry.key);
    if (list_key != nullptr && list_key->list_size > 0) {
      if (!entry.is_list) throw ConfigError(where + ": expected " + list_key->allowed + ", got a single value");
      for (std::size_t i = 0; i < entry.values.size(); ++i) {
        RefuseQuotedValue(entry, i, list_key->expected, where + " entry " + std::to_string(i));
      }
      list_key->set_list(file.base, entry.values, where);
      continue;
    }
    if (!sweep && entry.is_list) {
      const ConfigKey<Config>* key = schema.Find(entry.key);
      std::string list;
      for (const std::string& value : entry.values) list += (list.empty() ? "" : ", ") + value;
      throw ConfigError(where + ": expected a single value" + (key ? " (" + key->expected + ")" : std::string()) +
                        ", got the list [" + list + "]");
    }
    if (entry.key == "name") {
      file.name = entry.values.front();
    } else if (entry.key == "scenario") {
      file.scenario = entry.values.front();
    } else if (entry.key == "threads") {
      RefuseQuotedValue(entry, 0, "an integer in [0, 256]", where);
      double threads = 0.0;
      if (!ParseConfigReal(entry.values.front(), threads) || threads != std::floor(threads) || threads < 0 ||
          threads > 256) {
        throw ConfigError(where + ": value '" + entry.values.front() + "' is not an integer in [0, 256]");
      }
      file.threads = static_cast<int>(threads);
    } else if (sweep) {
      const std::string axis = entry.key.substr(6);
      const ConfigKey<Config>* key = schema.Find(axis);
      if (key == nullptr || key->list_size > 0) {
        throw ConfigError(entry.source + ": unknown sweep axis '" + entry.key + "'; valid axes: " + sweep_axes);
      }
      if (entry.values.empty()) {
        throw ConfigError(where + ": expected a non-empty list of values (" + key->allowed + ")");
      }
      for (std::size_t i = 0; i < entry.values.size(); ++i) {
        Config probe = file.base;
        if (!key->takes_text) RefuseQuotedValue(entry, i, key->expected, where + " entry " + std::to_string(i));
        key->set(probe, entry.values[i], where + " entry " + std::to_string(i));
      }
      bool replaced = false;
      for (SweepAxis& existing : file.sweep) {
        if (existing.key == axis) {
          existing.values = entry.values;
          replaced = true;
        }
      }
      if (!replaced) file.sweep.push_back({axis, entry.values});
    } else if (const ConfigKey<Config>* key = schema.Find(entry.key)) {
      if (!key->takes_text) RefuseQuotedValue(entry, 0, key->expected, where);
      key->set(file.base, entry.values.front(), where);
    } else {
      throw ConfigError(entry.source + ": unknown key '" + entry.key + "'; valid keys: " + valid_keys());
    }
  }
  schema.Validate(file.base, source);
  const std::vector<Config> runs = ExpandSweep(schema, file);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    schema.Validate(runs[i], source + " (sweep run " + std::to_string(i) + ")");
  }
  return file;
}

}  // namespace idlearn
