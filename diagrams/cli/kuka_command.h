#pragma once
/// @file
/// `idlearn run` and `idlearn dot` for scenario files of the KUKA study.

#include <string>

#include "diagrams/cli/kuka_report.h"
#include "diagrams/cli/merged_sweep.h"
#include "diagrams/cli/scenario_document.h"
#include "diagrams/cli/scenario_kind.h"

namespace idlearn {

/// The document applied to KukaConfigSchema() (throws ConfigError).
KukaScenarioFile LoadKukaScenarioFile(const ScenarioDocument& document, const std::string& source);
/// Runs the sweep (or the shard options.shard of it), writes DIR/summary.json and DIR/table.md (and CSV
/// logs runNNNN_*.csv, NNNN the run's index in the full sweep, if log_csv), prints Tables II and III and the
/// timing report to stdout; returns 0 if every run finished, else kExitRunsDidNotFinish (naming those runs on
/// stderr).
int RunKukaDocument(const ScenarioDocument& document, const std::string& source, const RunOptions& options);
/// Graphviz text of the KUKA diagram of the first run.
std::string KukaDocumentDot(const ScenarioDocument& document, const std::string& source);
/// summary.json and table.md of the whole sweep whose shards `idlearn merge` collected, rebuilt with the
/// same report code as `idlearn run` (throws ConfigError for a sweep the schema rejects).
MergedReport MergeKukaShards(const MergedSweep& sweep);
/// The KUKA keys for --help.
std::string DescribeKukaKeys();

}  // namespace idlearn
