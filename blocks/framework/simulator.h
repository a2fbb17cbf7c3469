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
/// final state included). After Initialize(), Step() and AdvanceTo() perform no heap allocation (given
/// allocation-free blocks).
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

  std::unique_ptr<OdeIntegrator> integrator_;
  std::vector<double> state_;
  std::vector<Monitor> monitors_;
  std::int64_t tick_ = 0;
  bool initialized_ = false;
};

}  // namespace idlearn
