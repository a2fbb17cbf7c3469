#pragma once
/// @file
/// The scenario kinds the command-line application can run, each behind the same three entry points.

#include <optional>
#include <string>
#include <vector>

#include "diagrams/cli/scenario_document.h"
#include "diagrams/cli/sweep_shard.h"

namespace idlearn {

/// How `idlearn run` writes and reports a sweep.
struct RunOptions {
  std::string out_dir;  ///< output folder; empty = out/<scenario name>
  int threads = 0;      ///< worker threads; 0 = the file's `threads`, else all cores
  bool quiet = false;   ///< no progress report
  /// run only this shard of the sweep (`--shard K/N`); default folder out/<scenario name>/shard-K-of-N
  std::optional<SweepShard> shard;
};

struct MergedSweep;
struct MergedReport;

/// One provided scenario kind (the value of a scenario file's `scenario` key). A new kind adds its files
/// and one entry in ScenarioKinds().
struct ScenarioKind {
  std::string name;
  /// One line per configuration key of the kind (for --help).
  std::string (*describe_keys)();
  /// Loads `document` (named `source`) with the kind's schema, runs its sweep, writes the outputs and
  /// prints the report; returns the exit code. Throws ConfigError for invalid configuration before
  /// anything is written.
  int (*run)(const ScenarioDocument& document, const std::string& source, const RunOptions& options);
  /// Graphviz text of the diagram of the first run of the document's sweep.
  std::string (*dot)(const ScenarioDocument& document, const std::string& source);
  /// summary.json and table.md of the whole sweep whose shards `idlearn merge` collected (see
  /// merged_sweep.h); nullptr for a kind without sweeps. Throws ConfigError for a sweep the kind's schema
  /// rejects.
  MergedReport (*merge)(const MergedSweep& sweep);
};

/// Every kind, the default ("planar") first.
const std::vector<ScenarioKind>& ScenarioKinds();
/// The kind named by `document`'s `scenario` key (the default kind if it has none). Throws ConfigError
/// naming `source` and the allowed kinds for an unknown one.
const ScenarioKind& ScenarioKindOf(const ScenarioDocument& document, const std::string& source);

}  // namespace idlearn
