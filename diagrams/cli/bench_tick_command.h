#pragma once
/// @file
/// `idlearn bench-tick CONFIG [--set k=v]... [--ticks N]`: the wall time of a scenario's control tick.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "diagrams/cli/scenario_document.h"

namespace CLI {
class App;
}  // namespace CLI

namespace idlearn {

/// The command line of `idlearn bench-tick`.
struct BenchTickRequest {
  static constexpr std::int64_t kDefaultTicks = 100000;
  static constexpr std::int64_t kMinTicks = 1;
  static constexpr std::int64_t kMaxTicks = 10000000;

  std::string config;                  ///< a provided scenario name or the path of a YAML scenario file
  std::vector<std::string> overrides;  ///< --set key=value, as `idlearn run`
  std::int64_t ticks = kDefaultTicks;  ///< timed controller ticks, in [kMinTicks, kMaxTicks]
};

/// Adds the `bench-tick` subcommand to `app`, filling `request` when parsed; returns the subcommand. A
/// --ticks outside [kMinTicks, kMaxTicks] is a parse error naming --ticks and the range.
CLI::App* AddBenchTickCommand(CLI::App& app, BenchTickRequest& request);

/// Builds the diagram of the first run of `document`'s sweep (kinds kuka and planar), sets its initial
/// conditions, steps it untimed until the GP window is full (warm-up), then steps it request.ticks more
/// times with Simulator::TimedStep(), timing the controller's share of each tick (discrete updates and
/// output evaluation) apart from the plant's integration, and counting the heap allocations of these
/// ticks (HeapAllocationCounter; the integration included). The run is as long as it needs: past the
/// scenario's duration_sec the diagram simply goes on (the KUKA policy holds its last goal, the planar
/// reference repeats its figure eight). Writes ONE JSON line to `out`: median_us, p99_us, p999_us, max_us
/// (controller, per tick), allocations_per_tick, ticks, joints, window_size, mode ("paper" for
/// gp.hyperparameter_period_ticks = 1, "amortised" for k > 1, "no_gp" for a variant without the GP) and
/// hyperparameter_period_ticks and worker_threads (read from the diagram's GP block), the plant's integration time, the
/// build and the machine. Returns 0. Throws ConfigError for a scenario of another kind or invalid configuration,
/// std::invalid_argument for ticks out of range.
int RunBenchTickCommand(const ScenarioDocument& document, const std::string& source, const BenchTickRequest& request,
                        std::ostream& out);

}  // namespace idlearn
