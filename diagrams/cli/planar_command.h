#pragma once
/// @file
/// `idlearn run` and `idlearn dot` for scenario files of the planar study.

#include <string>

#include "diagrams/cli/merged_sweep.h"
#include "diagrams/cli/planar_report.h"
#include "diagrams/cli/scenario_document.h"
#include "diagrams/cli/scenario_kind.h"

namespace idlearn {

/// The document applied to PlanarConfigSchema() (throws ConfigError).
PlanarScenarioFile LoadPlanarScenarioFile(const ScenarioDocument& document, const std::string& source);
/// Runs the sweep (or the shard options.shard of it), writes DIR/summary.json, DIR/table.md (and CSV logs
/// runNNNN_*.csv, NNNN the run's index in the full sweep, if log_csv), prints Table I and the timing report
/// to stdout; returns 0 if every run finished, else kExitRunsDidNotFinish (naming those runs on stderr).
int RunPlanarDocument(const ScenarioDocument& document, const std::string& source, const RunOptions& options);
/// Graphviz text of the planar diagram of the first run.
std::string PlanarDocumentDot(const ScenarioDocument& document, const std::string& source);
/// summary.json and table.md of the whole sweep whose shards `idlearn merge` collected, rebuilt with the
/// same report code as `idlearn run` (throws ConfigError for a sweep the schema rejects).
MergedReport MergePlanarShards(const MergedSweep& sweep);
/// The planar keys for --help.
std::string DescribePlanarKeys();

}  // namespace idlearn
