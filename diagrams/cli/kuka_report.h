#pragma once
/// @file
/// summary.json and table.md of a sweep of the KUKA study.

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "diagrams/cli/scenario_file.h"
#include "diagrams/cli/sweep_results.h"
#include "diagrams/kuka/kuka_config.h"
#include "diagrams/kuka/kuka_run_result.h"

namespace idlearn {

using KukaScenarioFile = ScenarioFile<KukaConfig>;

/// `{"scenario", "kind", "wall_seconds", "config", "swept_keys", "sweep", ["shard",] "runs": [...]}` (see
/// sweep_summary.h); each run records its index in the full sweep ("run"), its swept keys' values and
/// every metric of KukaRunResult.
std::string KukaSummaryJson(const KukaScenarioFile& file, const SweepResults<KukaRunResult>& results);

/// The result a run record of KukaSummaryJson() describes, for the run of configuration `config` (the
/// record's metrics; no CSV log). Throws ConfigError naming `where` and the field for a missing or
/// mistyped field.
KukaRunResult KukaRunFromRecord(const nlohmann::ordered_json& record, const KukaConfig& config,
                                const std::string& where);

/// Markdown: our Tables II (acceleration tracking error) and III (mean |w|), policies I-IV by learning
/// rate and variant, means over the seeds, beside the paper's simulated columns; then the per-run table.
/// A sweep over other keys too (e.g. `sweep.gp.kappa`) gets one pair of tables per setting of those keys,
/// each under "## Setting: key = value, ...", and a "setting" column in the per-run table.
std::string KukaTableMarkdown(const KukaScenarioFile& file, const std::vector<KukaRunResult>& results);

}  // namespace idlearn
