#pragma once
/// @file
/// summary.json and table.md of a sweep of the planar study.

#include <string>
#include <vector>

#include "diagrams/cli/scenario_file.h"
#include "diagrams/planar/planar_config.h"
#include "diagrams/planar/planar_run_result.h"

namespace idlearn {

using PlanarScenarioFile = ScenarioFile<PlanarConfig>;

/// `{"scenario": ..., "wall_seconds": ..., "config": {...}, "runs": [ {...}, ... ]}`, one record per run.
std::string SummaryJson(const PlanarScenarioFile& file, const std::vector<PlanarRunResult>& results,
                        double total_wall_seconds);

/// Markdown: Table I (tracking error per noise level, averaged over learning rates and seeds, CONST vs
/// GP+CONST, with the paper's values), the Fig. 2 data (per learning rate, averaged over noise <= 1e-3)
/// and the mean offsets per learning rate and noise level.
std::string TableMarkdown(const PlanarScenarioFile& file, const std::vector<PlanarRunResult>& results);

}  // namespace idlearn
