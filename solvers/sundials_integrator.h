#pragma once
/// @file
/// Shared base of the integrators over SUNDIALS (ArkodeExplicitIntegrator, CvodeIntegrator).

#include <memory>

#include "solvers/ode_integrator.h"

namespace idlearn {

namespace sundials_support {
class IntegratorBase;
}  // namespace sundials_support

/// An OdeIntegrator over one SUNDIALS package with scalar tolerances; a subclass only chooses and configures
/// the method in its constructor. A new integrator starts at t = 0 from x = 0 until Reset() is called.
/// Reset() restarts the method, so no history from before an input jump is reused; IntegrateTo() never steps
/// past its target time. All SUNDIALS objects are created by the constructor; Reset() and IntegrateTo() do
/// not allocate. After a failed IntegrateTo(), call Reset() before integrating again.
class SundialsIntegrator : public OdeIntegrator {
 public:
  ~SundialsIntegrator() override;
  SundialsIntegrator(const SundialsIntegrator&) = delete;
  SundialsIntegrator& operator=(const SundialsIntegrator&) = delete;

  void Reset(double t0_sec, const double* x0) final;
  /// Throws std::invalid_argument unless `t_final_sec` lies after the current time, and std::runtime_error
  /// naming the method (ARKODE or CVODE), the SUNDIALS flag and the time if the integration fails.
  void IntegrateTo(double t_final_sec, double* x) final;
  int size() const final;
  IntegratorStatistics statistics() const final;

 protected:
  /// Takes ownership of `impl`, the method a subclass has created and configured (not null).
  explicit SundialsIntegrator(std::unique_ptr<sundials_support::IntegratorBase> impl);

 private:
  std::unique_ptr<sundials_support::IntegratorBase> impl_;
};

}  // namespace idlearn
