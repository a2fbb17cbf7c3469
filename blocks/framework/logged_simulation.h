#pragma once
/// @file
/// A fixed-length, logged and timed simulation: the body every scenario's run shares.

#include <cstdint>
#include <string>

#include "blocks/framework/signal_logger.h"
#include "blocks/framework/simulator.h"
#include "solvers/percentiles.h"

namespace idlearn {

/// Simulates `ticks` control ticks of a diagram, logging the chosen output ports at every evaluation (rows
/// 0..ticks: each tick, and the state after the last one) and timing each tick. Usage: construct, Log() the
/// signals, set the initial conditions in context(), Run(), then read log() and simulator().context().
class LoggedSimulation {
 public:
  /// Throws std::invalid_argument if ticks < 1 or the log of ticks + 1 rows does not fit an int.
  LoggedSimulation(const Diagram& diagram, const SimulatorOptions& options, std::int64_t ticks);
  LoggedSimulation(const LoggedSimulation&) = delete;  // the simulator's monitor refers to this log
  LoggedSimulation& operator=(const LoggedSimulation&) = delete;

  /// Logs `port` under `label` (before Run()).
  void Log(OutputPort port, const std::string& label) { log_.AddSignal(port, label); }
  /// The context to set the initial conditions in (before Run()).
  Context& context() { return simulator_.context(); }
  /// Initializes the simulator and steps it `ticks` times; returns the tick durations' summary [us].
  SampleSummary Run();

  std::int64_t ticks() const { return ticks_; }
  const SignalLogger& log() const { return log_; }
  const Simulator& simulator() const { return simulator_; }

 private:
  std::int64_t ticks_;
  Simulator simulator_;
  SignalLogger log_;
};

}  // namespace idlearn
