#pragma once
/// @file
/// CVODE multistep integrator (Adams or BDF) of the continuous state.

#include "solvers/ode_integrator.h"
#include "solvers/sundials_integrator.h"

namespace idlearn {

/// CVODE: IntegratorKind::kCvodeAdams uses Adams-Moulton with a fixed-point nonlinear solver;
/// IntegratorKind::kCvodeBdf uses BDF with Newton iteration, a dense linear solver and a difference-quotient
/// Jacobian (stiff plants). Reset() re-initialises the method with CVodeReInit, so it restarts at order 1 and
/// no history from before an input jump is reused.
/// A right-hand side returning false is a recoverable failure (CVODE retries with smaller steps until it
/// gives up); an exception from it is caught and reported as unrecoverable.
class CvodeIntegrator final : public SundialsIntegrator {
 public:
  /// Integrator of `size` (>= 1) states. Prefer MakeOdeIntegrator(), which validates `settings`.
  /// Throws std::invalid_argument for a size < 1 or a kind that is not a CVODE method, and
  /// std::runtime_error if CVODE rejects the settings.
  CvodeIntegrator(int size, OdeRightHandSide rhs, const IntegratorSettings& settings);
};

}  // namespace idlearn
