#pragma once
/// @file
/// `idlearn run` and `idlearn dot` for scenario files of the planar study.

#include <string>

#include "diagrams/cli/planar_report.h"
#include "diagrams/cli/scenario_document.h"
#include "diagrams/cli/scenario_kind.h"

namespace idlearn {

/// The document applied to PlanarConfigSchema() (throws ConfigError).
PlanarScenarioFile LoadPlanarScenarioFile(const ScenarioDocument& document, const std::string& source);
/// Runs the sweep, writes DIR/summary.json, DIR/table.md (and CSV logs if log_csv), prints Table I and
/// the timing report to stdout; returns 0.
int RunPlanarDocument(const ScenarioDocument& document, const std::string& source, const RunOptions& options);
/// Graphviz text of the planar diagram of the first run.
std::string PlanarDocumentDot(const ScenarioDocument& document, const std::string& source);
/// The planar keys for --help.
std::string DescribePlanarKeys();

}  // namespace idlearn
