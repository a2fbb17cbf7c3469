#pragma once
/// @file
/// A fixed-length, watched, timed and optionally logged simulation: the body every scenario's run shares.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "blocks/framework/csv_signal_stream.h"
#include "blocks/framework/simulator.h"
#include "solvers/log_spaced_histogram.h"
#include "solvers/percentiles.h"

namespace idlearn {

/// A watched value that was not finite or beyond its bound, at the evaluation where the run stopped.
struct BoundViolation {
  std::string signal;     ///< the label given to Watch()
  int component = 0;      ///< index in the signal (the joint)
  double value = 0.0;     ///< the offending value
  double bound = 0.0;     ///< the bound on |value|
  std::int64_t tick = 0;  ///< tick of the evaluation
  double time_sec = 0.0;  ///< its time [s]
  /// "q[1] = 1.5e+03 is beyond the bound |q| <= 1000" or "tau[0] = nan is not finite".
  std::string Describe() const;
};

/// How a LoggedSimulation run went.
struct SimulationOutcome {
  std::int64_t ticks_run = 0;               ///< ticks completed: ticks() unless the run stopped early
  SampleSummary tick_us;                    ///< durations of the completed ticks [us] (see StepAndTime())
  std::optional<BoundViolation> violation;  ///< set if a watched value stopped the run
  std::optional<std::string> failure;       ///< the message of an exception that ended the run
  std::int64_t failure_tick = 0;            ///< the tick the exception came from
  double failure_time_sec = 0.0;            ///< its time [s]
  bool finished() const { return !violation && !failure; }
};

/// Simulates `ticks` control ticks of a diagram. At every evaluation (ticks 0..ticks: each tick, and the
/// state after the last one) it writes the Log()ged signals as a CSV row (if a log stream was given), then
/// checks the Watch()ed signals, then calls the monitors. A watched value that is not finite or beyond its
/// bound stops the run at that evaluation (the monitors are not called for it); an exception thrown by a
/// tick ends the run and is recorded, not rethrown. Memory does not grow with `ticks`: nothing is stored per
/// tick (the tick durations go into a fixed histogram). After Run()'s initialisation the ticks allocate
/// nothing given allocation-free blocks, monitors and log stream.
/// Usage: construct, Log()/Watch()/AddMonitor(), set the initial conditions in context(), Run().
class LoggedSimulation {
 public:
  /// Most ticks a run may have (1e8).
  static constexpr std::int64_t kMaxTicks = 100000000;

  /// Writes the CSV log to `csv_log` if not null (it must outlive the run). Throws std::invalid_argument
  /// unless 1 <= ticks <= kMaxTicks.
  LoggedSimulation(const Diagram& diagram, const SimulatorOptions& options, std::int64_t ticks,
                   std::ostream* csv_log = nullptr);
  LoggedSimulation(const LoggedSimulation&) = delete;  // the simulator's monitor refers to this object
  LoggedSimulation& operator=(const LoggedSimulation&) = delete;
  ~LoggedSimulation();

  /// Logs `port` under `label` in the CSV log (a no-op without a log stream). Before Run().
  void Log(OutputPort port, const std::string& label);
  /// Stops the run at the first evaluation at which a value of `port` is not finite or |value| > `bound`.
  /// Before Run(); throws std::invalid_argument for a null port or a bound that is not positive.
  void Watch(OutputPort port, const std::string& label, double bound);
  /// Calls `monitor` after each evaluation that passed the checks (must not allocate). Before Run().
  void AddMonitor(Simulator::Monitor monitor) { monitors_.push_back(std::move(monitor)); }
  /// The context to set the initial conditions in (before Run()).
  Context& context() { return simulator_.context(); }
  /// Initializes the simulator and steps it until `ticks` ticks ran, a watched value stopped it or a tick
  /// threw.
  SimulationOutcome Run();

  std::int64_t ticks() const { return ticks_; }
  const Simulator& simulator() const { return simulator_; }

 private:
  struct WatchedSignal {
    OutputPort port;
    std::string label;
    double bound;
  };
  void OnEvaluation(const Context& context);

  std::int64_t ticks_;
  Simulator simulator_;
  std::unique_ptr<CsvSignalStream> csv_;
  std::vector<WatchedSignal> watched_;
  std::vector<Simulator::Monitor> monitors_;
  std::unique_ptr<LogSpacedHistogram> tick_durations_;
  // The first violation, recorded in the tick without allocating.
  bool stopped_ = false;
  std::size_t violation_signal_ = 0;
  int violation_component_ = 0;
  double violation_value_ = 0.0;
  std::int64_t violation_tick_ = 0;
  double violation_time_sec_ = 0.0;
};

}  // namespace idlearn
