#include "solvers/sundials_integrator.h"

#include <utility>

#include "solvers/sundials_support.h"

namespace idlearn {

SundialsIntegrator::SundialsIntegrator(std::unique_ptr<sundials_support::IntegratorBase> impl)
    : impl_(std::move(impl)) {}

SundialsIntegrator::~SundialsIntegrator() = default;

void SundialsIntegrator::Reset(double t0_sec, const double* x0) { impl_->Reset(t0_sec, x0); }

void SundialsIntegrator::IntegrateTo(double t_final_sec, double* x) { impl_->IntegrateTo(t_final_sec, x); }

int SundialsIntegrator::size() const { return impl_->size(); }

IntegratorStatistics SundialsIntegrator::statistics() const { return impl_->Statistics(); }

}  // namespace idlearn
