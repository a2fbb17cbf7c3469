#pragma once
/// @file
/// Interface of the ODE integrators that advance a diagram's continuous state between control ticks.

#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace idlearn {

/// Right-hand side of x' = f(t, x): writes f(t, x) into `xdot` (both of the integrator's size).
/// Must not throw through the integrator; report failure by returning false.
using OdeRightHandSide = std::function<bool(double t, const double* x, double* xdot)>;

/// Which SUNDIALS method integrates the continuous state.
enum class IntegratorKind {
  kArkodeExplicit,  ///< ARKODE ERKStep, explicit Runge-Kutta (Dormand-Prince 5(4)), reset at each tick.
  kCvodeAdams,      ///< CVODE Adams-Moulton with a fixed-point nonlinear solver, re-initialised each tick.
  kCvodeBdf,        ///< CVODE BDF with Newton iteration and a dense linear solver (stiff plants).
};

/// Parses "arkode", "cvode_adams", "cvode_bdf"; throws std::invalid_argument naming the allowed values.
IntegratorKind ParseIntegratorKind(const std::string& name);
/// The name ParseIntegratorKind accepts for `kind`.
std::string IntegratorKindName(IntegratorKind kind);

/// Tolerances and limits of an integrator.
struct IntegratorSettings {
  IntegratorKind kind = IntegratorKind::kArkodeExplicit;
  double relative_tolerance = 1e-8;  ///< dimensionless, > 0
  double absolute_tolerance = 1e-8;  ///< in units of the state, > 0
  int max_steps_per_interval = 10000;
};

/// Cumulative counters since construction (not cleared by Reset).
struct IntegratorStatistics {
  std::int64_t steps = 0;
  std::int64_t rhs_evaluations = 0;
  std::int64_t resets = 0;
};

/// Advances x' = f(t, x) over one control interval at a time, restarting at each interval so that a
/// zero-order-hold input jump at the interval boundary is never smoothed over.
/// After construction, Reset() and IntegrateTo() perform no heap allocation.
class OdeIntegrator {
 public:
  virtual ~OdeIntegrator() = default;
  /// Restarts the method at time `t0_sec` from state `x0` (size()).
  virtual void Reset(double t0_sec, const double* x0) = 0;
  /// Integrates from the current time to `t_final_sec` (> current time) and writes the state into `x`.
  /// Throws std::runtime_error naming the method and the time if SUNDIALS reports a failure.
  virtual void IntegrateTo(double t_final_sec, double* x) = 0;
  /// Number of state variables.
  virtual int size() const = 0;
  virtual IntegratorStatistics statistics() const = 0;
};

/// Creates the integrator `settings.kind` for a state of `size` (>= 1) variables.
/// Throws std::invalid_argument for a non-positive size or tolerance.
std::unique_ptr<OdeIntegrator> MakeOdeIntegrator(int size, OdeRightHandSide rhs, const IntegratorSettings& settings);

}  // namespace idlearn
