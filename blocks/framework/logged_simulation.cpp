#include "blocks/framework/logged_simulation.h"

#include <cmath>
#include <exception>
#include <stdexcept>

#include "blocks/framework/tick_timing.h"
#include "solvers/message_number.h"

namespace idlearn {
namespace {

std::int64_t CheckedTicks(std::int64_t ticks) {
  if (ticks < 1 || ticks > LoggedSimulation::kMaxTicks) {
    throw std::invalid_argument("LoggedSimulation: ticks must be >= 1 and <= " +
                                std::to_string(LoggedSimulation::kMaxTicks) + ", got " + std::to_string(ticks));
  }
  return ticks;
}

}  // namespace

std::string BoundViolation::Describe() const {
  const std::string name = signal + "[" + std::to_string(component) + "]";
  if (!std::isfinite(value)) return name + " = " + MessageNumber(value) + " is not finite";
  return name + " = " + MessageNumber(value) + " is beyond the bound |" + signal + "| <= " + MessageNumber(bound);
}

LoggedSimulation::LoggedSimulation(const Diagram& diagram, const SimulatorOptions& options, std::int64_t ticks,
                                   std::ostream* csv_log)
    : ticks_(CheckedTicks(ticks)),
      simulator_(diagram, options),
      csv_(csv_log ? std::make_unique<CsvSignalStream>(*csv_log) : nullptr),
      tick_durations_(std::make_unique<LogSpacedHistogram>()) {
  simulator_.AddMonitor([this](const Context& context) { OnEvaluation(context); });
}

LoggedSimulation::~LoggedSimulation() = default;

void LoggedSimulation::Log(OutputPort port, const std::string& label) {
  if (csv_) csv_->AddSignal(port, label);
}

void LoggedSimulation::Watch(OutputPort port, const std::string& label, double bound) {
  if (port.block == nullptr) throw std::invalid_argument("LoggedSimulation: null port watched as '" + label + "'");
  if (!(bound > 0.0)) {
    throw std::invalid_argument("LoggedSimulation: bound of '" + label + "' must be > 0, got " + MessageNumber(bound));
  }
  watched_.push_back({port, label, bound});
}

void LoggedSimulation::OnEvaluation(const Context& context) {
  if (stopped_) return;
  if (csv_) csv_->Record(context);
  for (std::size_t s = 0; s < watched_.size(); ++s) {
    const ConstVectorView values = context.output(watched_[s].port);
    for (Eigen::Index i = 0; i < values.size(); ++i) {
      const double v = values[i];
      if (std::isfinite(v) && std::abs(v) <= watched_[s].bound) continue;
      stopped_ = true;
      violation_signal_ = s;
      violation_component_ = static_cast<int>(i);
      violation_value_ = v;
      violation_tick_ = context.tick();
      violation_time_sec_ = context.time_sec();
      return;
    }
  }
  for (const Simulator::Monitor& monitor : monitors_) monitor(context);
}

SimulationOutcome LoggedSimulation::Run() {
  SimulationOutcome outcome;
  stopped_ = false;
  *tick_durations_ = LogSpacedHistogram{};
  try {
    simulator_.Initialize();
    if (!stopped_) outcome.ticks_run = StepAndTime(simulator_, ticks_, *tick_durations_, [this] { return stopped_; });
  } catch (const std::exception& e) {
    outcome.failure = e.what();
    outcome.failure_tick = simulator_.context().tick();
    outcome.failure_time_sec = simulator_.context().time_sec();
    outcome.ticks_run = tick_durations_->count();
  }
  outcome.tick_us = tick_durations_->Summary();
  if (stopped_) {
    const WatchedSignal& s = watched_[violation_signal_];
    outcome.violation =
        BoundViolation{s.label, violation_component_, violation_value_, s.bound, violation_tick_, violation_time_sec_};
  }
  return outcome;
}

}  // namespace idlearn
