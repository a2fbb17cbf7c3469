#pragma once
/// @file
/// The settings a sweep varies besides the axes its report tables lay out (e.g. `sweep.gp.kappa` on the
/// KUKA grid): the runs grouped by them, so that no table cell averages over two settings.

#include <algorithm>
#include <cstddef>
#include <initializer_list>
#include <string>
#include <vector>

#include "diagrams/cli/scenario_file.h"
#include "diagrams/config_schema.h"

namespace idlearn {

/// The runs of one setting: their values of the other swept keys as "key = value, key = value" (empty
/// when the sweep varies nothing beyond the tables' axes), and their positions in the results.
struct SweepSetting {
  std::string label;
  std::vector<std::size_t> runs;
};

/// The keys of `sweep`'s axes that are not among `table_keys`, in axis order.
inline std::vector<std::string> OtherSweptKeys(const std::vector<SweepAxis>& sweep,
                                               std::initializer_list<const char*> table_keys) {
  std::vector<std::string> keys;
  for (const SweepAxis& axis : sweep) {
    const bool laid_out =
        std::any_of(table_keys.begin(), table_keys.end(), [&axis](const char* key) { return axis.key == key; });
    if (!laid_out && std::find(keys.begin(), keys.end(), axis.key) == keys.end()) keys.push_back(axis.key);
  }
  return keys;
}

/// Groups `results` (each with a `config`) by their values of OtherSweptKeys(), in the order in which each
/// setting first appears; a single group with an empty label if there is no other key.
template <class Config, class Result>
std::vector<SweepSetting> GroupRunsBySetting(const ConfigSchema<Config>& schema, const std::vector<SweepAxis>& sweep,
                                             std::initializer_list<const char*> table_keys,
                                             const std::vector<Result>& results) {
  const std::vector<std::string> keys = OtherSweptKeys(sweep, table_keys);
  std::vector<SweepSetting> settings;
  for (std::size_t i = 0; i < results.size(); ++i) {
    std::string label;
    if (!keys.empty()) {
      const auto values = schema.Flatten(results[i].config);
      for (const std::string& key : keys) {
        for (const auto& [name, value] : values) {
          if (name == key) label += (label.empty() ? "" : ", ") + key + " = " + value;
        }
      }
    }
    auto it =
        std::find_if(settings.begin(), settings.end(), [&label](const SweepSetting& s) { return s.label == label; });
    if (it == settings.end()) it = settings.insert(settings.end(), SweepSetting{label, {}});
    it->runs.push_back(i);
  }
  if (settings.empty()) settings.push_back(SweepSetting{});
  return settings;
}

}  // namespace idlearn
