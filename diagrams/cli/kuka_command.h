#pragma once
/// @file
/// `idlearn run` and `idlearn dot` for scenario files of the KUKA study.

#include <string>

#include "diagrams/cli/kuka_report.h"
#include "diagrams/cli/scenario_document.h"
#include "diagrams/cli/scenario_kind.h"

namespace idlearn {

/// The document applied to KukaConfigSchema() (throws ConfigError).
KukaScenarioFile LoadKukaScenarioFile(const ScenarioDocument& document, const std::string& source);
/// Runs the sweep, writes DIR/summary.json and DIR/table.md, prints Tables II and III and the timing
/// report to stdout; returns 0.
int RunKukaDocument(const ScenarioDocument& document, const std::string& source, const RunOptions& options);
/// Graphviz text of the KUKA diagram of the first run.
std::string KukaDocumentDot(const ScenarioDocument& document, const std::string& source);
/// The KUKA keys for --help.
std::string DescribeKukaKeys();

}  // namespace idlearn
