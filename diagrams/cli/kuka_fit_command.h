#pragma once
/// @file
/// `idlearn run` / `idlearn fit-rbd` and `idlearn dot` for scenario files of the KUKA rigid-body fit ("kuka_fit").

#include <string>

#include "diagrams/cli/scenario_document.h"
#include "diagrams/cli/scenario_file.h"
#include "diagrams/cli/scenario_kind.h"
#include "diagrams/kuka/kuka_fit.h"
#include "diagrams/kuka/kuka_fit_config.h"

namespace idlearn {

using KukaFitScenarioFile = ScenarioFile<KukaFitConfig>;

/// The document applied to KukaFitConfigSchema(). Throws ConfigError as ApplyScenarioDocument, and for a sweep
/// (a kuka_fit document is one experiment and one fit).
KukaFitScenarioFile LoadKukaFitScenarioFile(const ScenarioDocument& document, const std::string& source);
/// Runs the experiment and the fit, prints the report (per-joint held-out torque RMSE of the fitted and the
/// starting model, iterations, termination, times) and writes DIR/fitted_model.urdf and DIR/fit_summary.json
/// atomically; returns 0. Throws ConfigError for invalid configuration and std::runtime_error if the fit rejects
/// the samples (e.g. a non-finite value); nothing is written in either case.
int RunKukaFitDocument(const ScenarioDocument& document, const std::string& source, const RunOptions& options);
/// Graphviz text of the excitation diagram.
std::string KukaFitDocumentDot(const ScenarioDocument& document, const std::string& source);
/// The kuka_fit keys for --help.
std::string DescribeKukaFitKeys();

/// The report printed by RunKukaFitDocument (Markdown).
std::string KukaFitReport(const KukaFitScenarioFile& file, const KukaFitRunResult& result);
/// fit_summary.json: the configuration, per-joint RMSEs [N m] (training, held-out fitted, held-out start), sample
/// counts, iterations, stages, termination, costs, the fitted links and the times [s].
std::string KukaFitSummaryJson(const KukaFitScenarioFile& file, const KukaFitRunResult& result);

}  // namespace idlearn
