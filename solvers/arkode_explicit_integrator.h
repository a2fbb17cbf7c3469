#pragma once
/// @file
/// ARKODE explicit Runge-Kutta (Dormand-Prince 5(4)) integrator of the continuous state.

#include <memory>

#include "solvers/ode_integrator.h"

namespace idlearn {

/// ARKODE ERKStep with the adaptive Dormand-Prince 5(4) table and scalar tolerances. Reset() restarts
/// the method (ERKStepReset, so no derivative from before an input jump is reused); IntegrateTo() never
/// steps past its target time. The first step of an interval is the previous interval's step-size
/// estimate, capped at the interval length (one step per control tick on smooth plants).
/// All SUNDIALS objects are created by the constructor; Reset() and IntegrateTo() do not allocate.
/// A right-hand side returning false stops the integration (ERKStep cannot retry); an exception from it
/// is caught and reported. After a failed IntegrateTo(), call Reset() before integrating again.
class ArkodeExplicitIntegrator final : public OdeIntegrator {
 public:
  /// Integrator of `size` (>= 1) states; starts at t = 0 from x = 0 until Reset() is called.
  /// Prefer MakeOdeIntegrator(), which validates `settings`. Throws std::invalid_argument for a size < 1
  /// and std::runtime_error if ARKODE rejects the settings.
  ArkodeExplicitIntegrator(int size, OdeRightHandSide rhs, const IntegratorSettings& settings);
  ~ArkodeExplicitIntegrator() override;
  ArkodeExplicitIntegrator(const ArkodeExplicitIntegrator&) = delete;
  ArkodeExplicitIntegrator& operator=(const ArkodeExplicitIntegrator&) = delete;

  void Reset(double t0_sec, const double* x0) override;
  /// Throws std::invalid_argument unless `t_final_sec` lies after the current time, and std::runtime_error
  /// naming ARKODE, the SUNDIALS flag and the time if the integration fails.
  void IntegrateTo(double t_final_sec, double* x) override;
  int size() const override;
  IntegratorStatistics statistics() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace idlearn
