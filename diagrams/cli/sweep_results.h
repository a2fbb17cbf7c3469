#pragma once
/// @file
/// The results of the runs of a sweep (all of them, or one shard's) and where they sit in the full sweep.

#include <cstddef>
#include <optional>
#include <utility>
#include <vector>

#include "diagrams/cli/sweep_shard.h"

namespace idlearn {

/// Results of a sweep's runs, each with its index in the full sweep (which names its CSV log and its
/// record in summary.json), and their wall time.
template <class Result>
struct SweepResults {
  std::vector<Result> runs;              ///< in ascending order of run_indices
  std::vector<std::size_t> run_indices;  ///< index of each run in the full sweep
  std::size_t sweep_runs = 0;            ///< number of runs of the full sweep
  std::optional<SweepShard> shard;       ///< the shard these runs are, if `--shard` was given
  double wall_seconds = 0.0;             ///< wall time of the sweep [s] (merged shards: the sum of theirs)
  int workers = 1;                       ///< worker threads
};

/// The results of a whole sweep: `runs` are runs 0, 1, ... of a sweep of runs.size() runs.
template <class Result>
SweepResults<Result> WholeSweep(std::vector<Result> runs, double wall_seconds) {
  SweepResults<Result> results;
  results.sweep_runs = runs.size();
  for (std::size_t i = 0; i < runs.size(); ++i) results.run_indices.push_back(i);
  results.runs = std::move(runs);
  results.wall_seconds = wall_seconds;
  return results;
}

}  // namespace idlearn
