#pragma once
/// @file
/// summary.json and table.md of a sweep of the KUKA study.

#include <string>
#include <vector>

#include "diagrams/cli/scenario_file.h"
#include "diagrams/kuka/kuka_config.h"
#include "diagrams/kuka/kuka_run_result.h"

namespace idlearn {

using KukaScenarioFile = ScenarioFile<KukaConfig>;

/// `{"scenario", "wall_seconds", "config", "swept_keys", "runs": [...]}`; each run records its swept keys'
/// values and every metric of KukaRunResult.
std::string KukaSummaryJson(const KukaScenarioFile& file, const std::vector<KukaRunResult>& results,
                            double total_wall_seconds);

/// Markdown: our Tables II (acceleration tracking error) and III (mean |w|), policies I-IV by learning
/// rate and variant, means over the seeds, beside the paper's simulated columns; then the per-run table.
std::string KukaTableMarkdown(const KukaScenarioFile& file, const std::vector<KukaRunResult>& results);

}  // namespace idlearn
