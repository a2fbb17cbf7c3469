#pragma once
/// @file
/// Runs many scenario configurations on a pool of threads.

#include <functional>
#include <vector>

#include "diagrams/planar_scenario.h"
#include "diagrams/scenario_config.h"

namespace idlearn {

/// Runs every configuration (each builds its own diagram and Context) on `threads` workers (0 = one per
/// hardware thread) and returns the results in the order of `runs`. `progress(done, total)` is called
/// from the workers under a lock after each run. The first exception of any run is rethrown after all
/// workers stop.
std::vector<RunResult> RunSweep(const std::vector<ScenarioConfig>& runs, int threads,
                                const std::function<void(int done, int total)>& progress = {});

/// Runs one configuration of whichever provided scenario it names.
RunResult RunScenario(const ScenarioConfig& config);

}  // namespace idlearn
