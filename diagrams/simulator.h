#pragma once
/// @file
/// Advances one Context of a Diagram through integer control ticks.

#include <cstdint>
#include <functional>
#include <memory>
#include <vector>

#include "blocks/context.h"
#include "diagrams/diagram.h"
#include "solvers/ode_integrator.h"

namespace idlearn {

/// How a Simulator integrates and ticks.
struct SimulatorOptions {
  IntegratorSettings integrator;  ///< SUNDIALS method and tolerances for the continuous state
  double tick_period_sec = 0.0;   ///< base tick; 0 takes the diagram's shortest update period
};

/// Runs a Diagram in its own Context. Tick k happens at t_k = k * tick_period (an integer count, never
/// an accumulated sum). One Step():
///   1. evaluate every output at (t_k, x_c(t_k), x_d[k]) and call the monitors;
///   2. every update due at k computes x_d[k+1] from those same values; all are committed together;
///   3. integrate the continuous state from t_k to t_{k+1} with the step-1 values held (zero-order
///      hold), restarting the integrator at t_k so the input jump is never smoothed over.
/// After Initialize(), Step() and AdvanceTo() perform no heap allocation (given allocation-free blocks).
class Simulator {
 public:
  /// Called after the outputs of each tick are evaluated (for logging); must not allocate.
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

  /// Prepares the integrator from the Context's current continuous state; sets tick 0.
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
  std::unique_ptr<OdeIntegrator> integrator_;
  std::vector<double> state_;
  std::vector<Monitor> monitors_;
  std::int64_t tick_ = 0;
  bool initialized_ = false;
};

}  // namespace idlearn
