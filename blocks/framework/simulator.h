#pragma once
/// @file
/// Advances one Context of a Diagram through integer control ticks.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "solvers/ode_integrator.h"

namespace idlearn {

/// How a Simulator integrates and ticks.
struct SimulatorOptions {
  IntegratorSettings integrator;  ///< SUNDIALS method and tolerances for the continuous state
  double tick_period_sec = 0.0;   ///< base tick; 0 takes the diagram's shortest update period
};

/// Wall-clock durations [us] of the phases of one Simulator::TimedStep() (steady clock), numbered as in
/// Simulator's class comment: the controller's share of a tick is everything but the plant's integration.
struct StepPhaseDurations {
  double discrete_update_us = 0.0;    ///< phases 1-2: stale outputs re-evaluated, the due updates committed
  double integration_us = 0.0;        ///< phase 3: the continuous state integrated over the tick (0 without any)
  double output_evaluation_us = 0.0;  ///< phase 4: every output evaluated at the new tick, the monitors called
  /// The control tick without the plant integration: discrete_update_us + output_evaluation_us.
  double controller_us() const { return discrete_update_us + output_evaluation_us; }
};

/// Runs a Diagram in its own Context. Tick k happens at t_k = k * tick_period (an integer count, never
/// an accumulated sum). The outputs are kept consistent with the state: Initialize() evaluates them at
/// tick 0, and every Step() ends by evaluating them at its new tick, so after Step() or AdvanceTo() the
/// Context's outputs belong to its time and state. One Step() from tick k:
///   1. (only if the Context was changed since, e.g. by SetContinuousState) re-evaluate the outputs;
///   2. every update due at k computes x_d[k+1] from the outputs of tick k; all are committed together;
///   3. integrate the continuous state from t_k to t_{k+1} with the tick-k outputs held (zero-order
///      hold), restarting the integrator at t_k so the input jump is never smoothed over;
///   4. evaluate every output at (t_{k+1}, x_c(t_{k+1}), x_d[k+1]).
/// The monitors are called after every evaluation, so a logger records ticks 0..K after K steps (the
/// final state included). After Initialize(), Step(), TimedStep() and AdvanceTo() perform no heap
/// allocation (given allocation-free blocks). TimedStep() times phases 1-2, 3 and 4 apart, so a benchmark
/// can time the controller (updates and output evaluation) without the plant's integration.
class Simulator {
 public:
  /// Called after the outputs are evaluated (for logging): once per tick, and again for a tick whose
  /// Context was changed between steps; must not allocate.
  using Monitor = std::function<void(const Context&)>;

  /// Creates a Context for `diagram` (which must outlive the Simulator). Throws std::invalid_argument
  /// if there is no tick period (no periodic block and options.tick_period_sec == 0).
  explicit Simulator(const Diagram& diagram, SimulatorOptions options = {});
  ~Simulator();

  Context& context() { return *context_; }
  const Context& context() const { return *context_; }
  const Diagram& diagram() const { return diagram_; }
  double tick_period_sec() const { return tick_period_sec_; }
  /// Adds a monitor (before Initialize()).
  void AddMonitor(Monitor monitor) { monitors_.push_back(std::move(monitor)); }

  /// Prepares the integrator from the Context's current continuous state; sets tick 0, evaluates the
  /// outputs and calls the monitors.
  void Initialize();
  /// Performs one tick (see the class comment).
  void Step();
  /// Performs one tick exactly as Step() (same results, no allocation) and returns the durations of its
  /// phases, e.g. to time the controller apart from the plant's integration.
  StepPhaseDurations TimedStep();
  /// Steps until the time reaches `t_sec` (ticks whose start lies before `t_sec`, to within 1e-9 tick).
  void AdvanceTo(double t_sec);
  /// Integrator counters since Initialize().
  IntegratorStatistics integrator_statistics() const;

 private:
  const Diagram& diagram_;
  SimulatorOptions options_;
  double tick_period_sec_;
  std::unique_ptr<Context> context_;
  void EvaluateOutputs();
  /// Step() body; times its phases into `durations` unless it is null.
  void StepPhases(StepPhaseDurations* durations);

  std::unique_ptr<OdeIntegrator> integrator_;
  std::vector<double> state_;
  std::vector<Monitor> monitors_;
  std::int64_t tick_ = 0;
  bool initialized_ = false;
};

}  // namespace idlearn
