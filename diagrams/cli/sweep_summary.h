#pragma once
/// @file
/// The parts of summary.json that every sweep kind writes the same way: the scenario kind, the sweep's
/// axes and size, the shard, and each run's index in the sweep. With them a summary describes its sweep
/// completely, so that `idlearn merge` can rebuild the runs' configurations from shard summaries.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "diagrams/cli/scenario_file.h"
#include "diagrams/cli/sweep_results.h"

namespace idlearn {

/// Sets root["kind"] = kind.
inline void AddScenarioKind(nlohmann::ordered_json& root, const std::string& kind) { root["kind"] = kind; }

/// Sets root["sweep"] = {"axes": [{"key": k, "values": [text, ...]}, ...], "runs": sweep_runs} and, for a
/// shard, root["shard"] = {"index": K, "count": N} (K 1-based; run i belongs to shard (i mod N) + 1).
template <class Result>
void AddSweepSection(nlohmann::ordered_json& root, const std::vector<SweepAxis>& axes,
                     const SweepResults<Result>& results) {
  nlohmann::ordered_json sweep;
  sweep["axes"] = nlohmann::ordered_json::array();
  for (const SweepAxis& axis : axes) sweep["axes"].push_back({{"key", axis.key}, {"values", axis.values}});
  sweep["runs"] = results.sweep_runs;
  root["sweep"] = sweep;
  if (results.shard) root["shard"] = {{"index", results.shard->index()}, {"count", results.shard->count()}};
}

/// A run record that starts with {"run": index in the full sweep}.
inline nlohmann::ordered_json RunRecord(std::size_t run_index) {
  nlohmann::ordered_json record;
  record["run"] = run_index;
  return record;
}

}  // namespace idlearn
