#pragma once
/// @file
/// summary.json and table.md of a set of runs, and atomic file output.

#include <string>
#include <vector>

#include "diagrams/planar_scenario.h"
#include "diagrams/scenario_config.h"

namespace idlearn {

/// `{"scenario": ..., "wall_seconds": ..., "config": {...}, "runs": [ {...}, ... ]}`, one record per run.
std::string SummaryJson(const ScenarioFile& file, const std::vector<RunResult>& results, double total_wall_seconds);

/// Markdown: Table I (tracking error per noise level, averaged over learning rates and seeds, CONST vs
/// GP+CONST, with the paper's values), the Fig. 2 data (per learning rate, averaged over noise <= 1e-3)
/// and a per-configuration table.
std::string TableMarkdown(const ScenarioFile& file, const std::vector<RunResult>& results);

/// Writes `content` to `path` through a uniquely named temporary file in the same directory, flushed to
/// disk, and a rename, so `path` is either absent, its old version, or complete. Throws
/// std::runtime_error naming the path.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace idlearn
