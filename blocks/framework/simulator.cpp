#include "blocks/framework/simulator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace idlearn {

Simulator::Simulator(const Diagram& diagram, SimulatorOptions options)
    : diagram_(diagram),
      options_(options),
      tick_period_sec_(options.tick_period_sec > 0.0 ? options.tick_period_sec : diagram.tick_period_sec()),
      context_(diagram.CreateContext()) {
  if (!(tick_period_sec_ > 0.0)) {
    throw std::invalid_argument(
        "Simulator: no tick period; the diagram has no periodic update, so set SimulatorOptions::tick_period_sec > 0");
  }
  // Update periods are counted in the diagram's base ticks: another tick would run them at the wrong rate.
  if (diagram.tick_period_sec() > 0.0 && tick_period_sec_ != diagram.tick_period_sec()) {
    throw std::invalid_argument("Simulator: SimulatorOptions::tick_period_sec = " + std::to_string(tick_period_sec_) +
                                " s differs from the diagram's base tick " + std::to_string(diagram.tick_period_sec()) +
                                " s (its shortest update period); leave it 0 for diagrams with periodic updates");
  }
}

Simulator::~Simulator() = default;

void Simulator::Initialize() {
  tick_ = 0;
  context_->SetTick(0, 0.0);
  const int n = diagram_.continuous_state_size();
  state_.assign(context_->continuous(), context_->continuous() + n);
  if (n > 0) {
    Context* context = context_.get();
    const Diagram* diagram = &diagram_;
    integrator_ = MakeOdeIntegrator(
        n,
        [context, diagram](double, const double* x, double* xdot) {
          diagram->CalcTimeDerivatives(*context, x, xdot);
          return true;
        },
        options_.integrator);
  }
  initialized_ = true;
  EvaluateOutputs();
}

void Simulator::EvaluateOutputs() {
  diagram_.EvaluateOutputs(*context_);
  for (const Monitor& monitor : monitors_) monitor(*context_);
}

void Simulator::Step() { StepPhases(nullptr); }

StepPhaseDurations Simulator::TimedStep() {
  StepPhaseDurations durations;
  StepPhases(&durations);
  return durations;
}

namespace {

using Clock = std::chrono::steady_clock;

/// Microseconds from `start` to now, and `start` moved to now.
double LapMicroseconds(Clock::time_point& start) {
  const Clock::time_point now = Clock::now();
  const double us = std::chrono::duration<double, std::micro>(now - start).count();
  start = now;
  return us;
}

}  // namespace

void Simulator::StepPhases(StepPhaseDurations* durations) {
  if (!initialized_) throw std::logic_error("Simulator::Step() before Initialize()");
  Clock::time_point lap;
  if (durations) lap = Clock::now();
  const double t = static_cast<double>(tick_) * tick_period_sec_;
  if (context_->tick() != tick_ || context_->time_sec() != t) context_->SetTick(tick_, t);
  if (!context_->outputs_current()) EvaluateOutputs();
  diagram_.ApplyDiscreteUpdates(*context_);
  ++tick_;
  const double t_next = static_cast<double>(tick_) * tick_period_sec_;
  if (durations) durations->discrete_update_us = LapMicroseconds(lap);
  if (integrator_) {
    double* x = state_.data();
    std::copy(context_->continuous(), context_->continuous() + state_.size(), x);
    integrator_->Reset(t, x);
    integrator_->IntegrateTo(t_next, x);
    std::copy(x, x + state_.size(), context_->continuous());
    if (durations) durations->integration_us = LapMicroseconds(lap);
  }
  context_->SetTick(tick_, t_next);
  EvaluateOutputs();
  if (durations) durations->output_evaluation_us = LapMicroseconds(lap);
}

void Simulator::AdvanceTo(double t_sec) {
  const std::int64_t last = static_cast<std::int64_t>(std::ceil(t_sec / tick_period_sec_ - 1e-9));
  while (tick_ < last) Step();
}

IntegratorStatistics Simulator::integrator_statistics() const {
  return integrator_ ? integrator_->statistics() : IntegratorStatistics{};
}

}  // namespace idlearn
