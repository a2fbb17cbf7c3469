#pragma once
/// @file
/// CVODE multistep integrator (Adams or BDF) of the continuous state.

#include <memory>

#include "solvers/ode_integrator.h"

namespace idlearn {

/// CVODE with scalar tolerances: IntegratorKind::kCvodeAdams uses Adams-Moulton with a fixed-point
/// nonlinear solver; IntegratorKind::kCvodeBdf uses BDF with Newton iteration, a dense linear solver and
/// a difference-quotient Jacobian (stiff plants). Reset() re-initialises the method (CVodeReInit, so it
/// restarts at order 1 and no history from before an input jump is reused); IntegrateTo() never steps
/// past its target time. All SUNDIALS objects are created by the constructor; Reset() and IntegrateTo()
/// do not allocate.
/// A right-hand side returning false is a recoverable failure (CVODE retries with smaller steps until it
/// gives up); an exception from it is caught and reported as unrecoverable. After a failed IntegrateTo(),
/// call Reset() before integrating again.
class CvodeIntegrator final : public OdeIntegrator {
 public:
  /// Integrator of `size` (>= 1) states; starts at t = 0 from x = 0 until Reset() is called.
  /// Prefer MakeOdeIntegrator(), which validates `settings`. Throws std::invalid_argument for a size < 1
  /// or a kind that is not a CVODE method, and std::runtime_error if CVODE rejects the settings.
  CvodeIntegrator(int size, OdeRightHandSide rhs, const IntegratorSettings& settings);
  ~CvodeIntegrator() override;
  CvodeIntegrator(const CvodeIntegrator&) = delete;
  CvodeIntegrator& operator=(const CvodeIntegrator&) = delete;

  void Reset(double t0_sec, const double* x0) override;
  /// Throws std::invalid_argument unless `t_final_sec` lies after the current time, and std::runtime_error
  /// naming CVODE, the SUNDIALS flag and the time if the integration fails.
  void IntegrateTo(double t_final_sec, double* x) override;
  int size() const override;
  IntegratorStatistics statistics() const override;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace idlearn
