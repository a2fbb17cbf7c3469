#pragma once
/// @file
/// ARKODE explicit Runge-Kutta (Dormand-Prince 5(4)) integrator of the continuous state.

#include "solvers/ode_integrator.h"
#include "solvers/sundials_integrator.h"

namespace idlearn {

/// ARKODE ERKStep with the adaptive Dormand-Prince 5(4) table. Reset() restarts the method with ERKStepReset,
/// so no derivative from before an input jump is reused. The first step of an interval is the previous
/// interval's step-size estimate, capped at the interval length (one step per control tick on smooth plants).
/// A right-hand side returning false stops the integration (ERKStep cannot retry); an exception from it
/// is caught and reported.
class ArkodeExplicitIntegrator final : public SundialsIntegrator {
 public:
  /// Integrator of `size` (>= 1) states. Prefer MakeOdeIntegrator(), which validates `settings`.
  /// Throws std::invalid_argument for a size < 1 and std::runtime_error if ARKODE rejects the settings.
  ArkodeExplicitIntegrator(int size, OdeRightHandSide rhs, const IntegratorSettings& settings);
};

}  // namespace idlearn
