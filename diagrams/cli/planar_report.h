#pragma once
/// @file
/// summary.json and table.md of a sweep of the planar study.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "diagrams/cli/scenario_file.h"
#include "diagrams/cli/sweep_results.h"
#include "diagrams/planar/planar_config.h"
#include "diagrams/planar/planar_run_result.h"

namespace idlearn {

using PlanarScenarioFile = ScenarioFile<PlanarConfig>;

/// `{"scenario", "kind", "wall_seconds", "config", "sweep", ["shard",] "runs": [...]}` (see sweep_summary.h):
/// one record per run, each starting with its index in the full sweep ("run").
std::string SummaryJson(const PlanarScenarioFile& file, const SweepResults<PlanarRunResult>& results);

/// The result a run record of SummaryJson() describes, for the run of configuration `config` (the
/// record's metrics; no CSV log). Throws ConfigError naming `where` and the field for a missing or
/// mistyped field.
PlanarRunResult PlanarRunFromRecord(const nlohmann::ordered_json& record, const PlanarConfig& config,
                                    const std::string& where);

/// Markdown: Table I (tracking error per noise level, averaged over learning rates and seeds, CONST vs
/// GP+CONST, with the paper's values), the Fig. 2 data (per learning rate, averaged over noise <= 1e-3)
/// and the mean offsets per learning rate and noise level. A sweep over other keys too (e.g.
/// `sweep.gp.kappa`) gets one set of these tables per setting of those keys, each under
/// "## Setting: key = value, ...".
std::string TableMarkdown(const PlanarScenarioFile& file, const std::vector<PlanarRunResult>& results);

}  // namespace idlearn
