#pragma once
/// @file
/// `idlearn merge DIR... [--out DIR]`: the summary.json and table.md of a whole sweep from the output
/// folders of its shards (`idlearn run --shard K/N`), identical to those of an unsharded run but for the
/// wall-time figures.

#include <iosfwd>
#include <string>
#include <vector>

#include "diagrams/cli/merged_sweep.h"
#include "diagrams/cli/shard_summary.h"

namespace CLI {
class App;
}  // namespace CLI

namespace idlearn {

/// The command line of `idlearn merge`.
struct MergeRequest {
  std::vector<std::string> folders;  ///< the shards' output folders, in any order
  std::string out_dir;               ///< output folder; empty = out/<scenario name>
};

/// Adds the `merge` subcommand to `app`, filling `request` when parsed; returns the subcommand.
CLI::App* AddMergeCommand(CLI::App& app, MergeRequest& request);

/// The sweep that `shards` ran, with every run's record in the order of the sweep. Throws ConfigError
/// naming the folder for: shards of different sweeps (naming the first field that differs), of different
/// shard counts, a shard given twice, a missing shard, a run in two shards, a run in a shard it does not
/// belong to, a run missing from its shard.
MergedSweep CollectShards(const std::vector<ShardSummary>& shards);

/// Reads the shards, rebuilds the sweep's results with its kind's report code, checks that every run's
/// record and the sweep's description came through unchanged, writes OUT/summary.json and OUT/table.md
/// (and copies the shards' per-run CSV logs runNNNN_*.csv into OUT), prints the table and the output
/// paths to `out`; returns 0, or kExitRunsDidNotFinish if a run's record has a status other than ok. Throws ConfigError
/// (exit code 2, nothing written) for an invalid set of shards (see CollectShards()) or an OUT that is one of the shard
/// folders.
int RunMergeCommand(const MergeRequest& request, std::ostream& out);

}  // namespace idlearn
