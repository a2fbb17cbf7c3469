#pragma once
/// @file
/// What `idlearn merge` hands a scenario kind: the sweep that its shards ran (as their summaries describe
/// it) and every run's record, and what the kind gives back: the summary and table of the whole sweep.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "diagrams/cli/scenario_document.h"
#include "diagrams/cli/scenario_file.h"
#include "diagrams/cli/sweep_results.h"
#include "diagrams/config_error.h"
#include "diagrams/config_schema.h"

namespace idlearn {

/// A sweep rebuilt from the summaries of all its shards.
struct MergedSweep {
  std::string kind;                                         ///< scenario kind ("planar", "kuka")
  std::string name;                                         ///< the scenario's name
  std::string source;                                       ///< names the summary the sweep was read from in messages
  std::vector<std::pair<std::string, std::string>> config;  ///< the base configuration, key -> value text
  std::vector<SweepAxis> axes;                              ///< the sweep's axes, first outermost
  std::vector<nlohmann::ordered_json> records;              ///< records[i]: the record of run i
  std::vector<std::string> record_sources;                  ///< names records[i] in messages
  double wall_seconds = 0.0;                                ///< the sum of the shards' sweep wall times [s]
};

/// The outputs of a merged sweep, as an unsharded run writes them.
struct MergedReport {
  std::string summary_json;
  std::string table_md;
  std::size_t unfinished_runs = 0;  ///< runs whose status is not ok
};

/// The scenario file `sweep` describes, read with `schema` (validated as a scenario file is). Throws
/// ConfigError naming `sweep.source` for a key or value the schema refuses.
template <class Config>
ScenarioFile<Config> RebuildScenarioFile(const ConfigSchema<Config>& schema, const MergedSweep& sweep) {
  ScenarioDocument document;
  document.entries.push_back({"name", {sweep.name}, false, sweep.source});
  document.entries.push_back({"scenario", {sweep.kind}, false, sweep.source});
  for (const auto& [key, text] : sweep.config) {
    const ConfigKey<Config>* config_key = schema.Find(key);
    if (config_key == nullptr || config_key->list_size == 0 || text.size() < 2 || text.front() != '[' ||
        text.back() != ']') {
      document.entries.push_back({key, {text}, false, sweep.source + ": config"});
      continue;
    }
    ScenarioEntry entry{key, {}, true, sweep.source + ": config"};  // "[a, b, c]", the getter's form of a list
    const std::string items = text.substr(1, text.size() - 2);
    for (std::size_t begin = 0; begin <= items.size();) {
      std::size_t end = items.find(',', begin);
      if (end == std::string::npos) end = items.size();
      std::string item = items.substr(begin, end - begin);
      item.erase(0, item.find_first_not_of(' '));
      item.erase(item.find_last_not_of(' ') + 1);
      if (!item.empty()) entry.values.push_back(item);
      begin = end + 1;
    }
    document.entries.push_back(std::move(entry));
  }
  for (const SweepAxis& axis : sweep.axes) {
    document.entries.push_back({"sweep." + axis.key, axis.values, true, sweep.source + ": sweep"});
  }
  return ApplyScenarioDocument(schema, document, sweep.source);
}

/// The results of the whole sweep: run i of configuration configs[i] read from sweep.records[i] by
/// `from_record(record, config, where)`. Throws ConfigError naming `sweep.source` if the number of
/// records is not the number of runs.
template <class Result, class Config, class FromRecord>
SweepResults<Result> RebuildSweepResults(const std::vector<Config>& configs, const MergedSweep& sweep,
                                         FromRecord from_record) {
  if (configs.size() != sweep.records.size()) {
    throw ConfigError(sweep.source + ": the sweep has " + std::to_string(configs.size()) + " runs, the shards hold " +
                      std::to_string(sweep.records.size()));
  }
  std::vector<Result> runs;
  runs.reserve(configs.size());
  for (std::size_t i = 0; i < configs.size(); ++i) {
    runs.push_back(from_record(sweep.records[i], configs[i], sweep.record_sources[i]));
  }
  return WholeSweep(std::move(runs), sweep.wall_seconds);
}

}  // namespace idlearn
