#include "solvers/cvode_integrator.h"

#include <cvode/cvode.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "solvers/sundials_support.h"

namespace idlearn {

namespace {
constexpr sundials_support::PackageFunctions kCvodeFunctions = {
    /*get_return_flag_name=*/&CVodeGetReturnFlagName,
    /*get_num_steps=*/&CVodeGetNumSteps,
    /*get_current_time=*/&CVodeGetCurrentTime,
    /*free_memory=*/&CVodeFree,
    /*restart=*/&CVodeReInit,
    /*restart_name=*/"CVodeReInit",
    /*set_stop_time=*/&CVodeSetStopTime,
    /*set_stop_time_name=*/"CVodeSetStopTime",
    /*evolve=*/&CVode,
    /*evolve_normal_task=*/CV_NORMAL,
};

// The CVODE method (Adams or BDF) with its solvers; Reset() and IntegrateTo() are IntegratorBase's.
class CvodeImpl final : public sundials_support::IntegratorBase {
 public:
  CvodeImpl(int size, OdeRightHandSide rhs, const IntegratorSettings& settings) {
    sundials_support::RequireValidArguments("CvodeIntegrator", size, rhs);
    if (settings.kind != IntegratorKind::kCvodeAdams && settings.kind != IntegratorKind::kCvodeBdf) {
      throw std::invalid_argument("CvodeIntegrator: settings.kind = \"" + IntegratorKindName(settings.kind) +
                                  "\" is not a CVODE method; allowed are \"cvode_adams\", \"cvode_bdf\"");
    }
    try {
      Configure(size, std::move(rhs), settings);
    } catch (...) {
      FreeMemoryAndSolvers();  // the destructor does not run
      throw;
    }
  }

  ~CvodeImpl() override { FreeMemoryAndSolvers(); }

 private:
  void Configure(int size, OdeRightHandSide rhs, const IntegratorSettings& settings) {
    const bool bdf = settings.kind == IntegratorKind::kCvodeBdf;
    CreateContextAndState(bdf ? "CVODE BDF (Newton, dense)" : "CVODE Adams (fixed point)", kCvodeFunctions, size,
                          std::move(rhs));
    AdoptMemory(CVodeCreate(bdf ? CV_BDF : CV_ADAMS, context()), "CVodeCreate");
    Check(CVodeSetErrHandlerFn(memory(), &ErrorHandler, callback_data()), "CVodeSetErrHandlerFn");
    Check(CVodeInit(memory(), &RightHandSide, 0.0, state()), "CVodeInit");
    Check(CVodeSetUserData(memory(), callback_data()), "CVodeSetUserData");
    Check(CVodeSStolerances(memory(), settings.relative_tolerance, settings.absolute_tolerance), "CVodeSStolerances");
    Check(CVodeSetMaxNumSteps(memory(), settings.max_steps_per_interval), "CVodeSetMaxNumSteps");
    if (bdf) {
      // Newton iteration is CVODE's default nonlinear solver; the Jacobian is a difference quotient.
      jacobian_ = RequireCreated(SUNDenseMatrix(size, size, context()), "SUNDenseMatrix");
      linear_solver_ = RequireCreated(SUNLinSol_Dense(state(), jacobian_, context()), "SUNLinSol_Dense");
      Check(CVodeSetLinearSolver(memory(), linear_solver_, jacobian_), "CVodeSetLinearSolver");
      error_weights_ = RequireCreated(N_VClone(state()), "N_VClone");
      Check(CVodeSetJacFn(memory(), &DifferenceQuotientJacobian), "CVodeSetJacFn");
    } else {
      nonlinear_solver_ = RequireCreated(SUNNonlinSol_FixedPoint(state(), 0, context()), "SUNNonlinSol_FixedPoint");
      Check(CVodeSetNonlinearSolver(memory(), nonlinear_solver_), "CVodeSetNonlinearSolver");
    }
    WarmUp();
  }

  void FreeMemoryAndSolvers() {
    // CVodeFree detaches the solvers; they are freed afterwards.
    FreeMemory();
    if (nonlinear_solver_ != nullptr) SUNNonlinSolFree(nonlinear_solver_);
    if (linear_solver_ != nullptr) SUNLinSolFree(linear_solver_);
    if (jacobian_ != nullptr) SUNMatDestroy(jacobian_);
    if (error_weights_ != nullptr) N_VDestroy(error_weights_);
    nonlinear_solver_ = nullptr;
    linear_solver_ = nullptr;
    jacobian_ = nullptr;
    error_weights_ = nullptr;
  }

  // Dense difference-quotient Jacobian with CVODE's own increments (CVODE's built-in one allocates a
  // vector header per evaluation): column j is (f(t, y + inc_j e_j) - f(t, y)) / inc_j with
  // inc_j = max(sqrt(uround) |y_j|, min_inc / ewt_j), min_inc = 1000 |h| uround N ||f||_wrms (1 if f = 0).
  static int DifferenceQuotientJacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix jacobian, void* user_data,
                                        N_Vector tmp1, N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
    auto* self = static_cast<CvodeImpl*>(static_cast<IntegratorBase*>(user_data));
    const int n = self->size();
    double* y_data = N_VGetArrayPointer(y);
    const double* f_data = N_VGetArrayPointer(fy);
    const double* f_perturbed = N_VGetArrayPointer(tmp1);
    int flag = CVodeGetErrWeights(self->memory(), self->error_weights_);
    if (flag != CV_SUCCESS) return -1;
    const double* weights = N_VGetArrayPointer(self->error_weights_);
    sunrealtype h = 0.0;
    CVodeGetCurrentStep(self->memory(), &h);
    double sum_squares = 0.0;
    for (int i = 0; i < n; ++i) sum_squares += (f_data[i] * weights[i]) * (f_data[i] * weights[i]);
    const double f_norm = std::sqrt(sum_squares / n);
    const double root_roundoff = std::sqrt(SUN_UNIT_ROUNDOFF);
    const double min_increment = f_norm != 0.0 ? 1000.0 * std::abs(h) * SUN_UNIT_ROUNDOFF * n * f_norm : 1.0;
    for (int j = 0; j < n; ++j) {
      const double y_saved = y_data[j];
      const double increment = std::max(root_roundoff * std::abs(y_saved), min_increment / weights[j]);
      y_data[j] = y_saved + increment;
      flag = RightHandSide(t, y, tmp1, user_data);
      y_data[j] = y_saved;
      if (flag != 0) return flag;
      double* column = SUNDenseMatrix_Column(jacobian, j);
      const double inverse = 1.0 / increment;
      for (int i = 0; i < n; ++i) column[i] = (f_perturbed[i] - f_data[i]) * inverse;
    }
    return 0;
  }

  // CVODE sets up its linear solver (and clones the Jacobian matrix) lazily, in the first CVode() call
  // after creation; one step of x' = 0 does it here so that Reset() and IntegrateTo() never allocate.
  void WarmUp() {
    BeginWarmUp();
    Check(CVodeSetStopTime(memory(), 1.0), "CVodeSetStopTime");
    sunrealtype t_reached = 0.0;
    Check(CVode(memory(), 1.0, state(), &t_reached, CV_NORMAL), "CVode (warm-up)");
    EndWarmUp();
  }

  N_Vector error_weights_ = nullptr;  // BDF: scratch of the difference-quotient Jacobian
  SUNMatrix jacobian_ = nullptr;
  SUNLinearSolver linear_solver_ = nullptr;
  SUNNonlinearSolver nonlinear_solver_ = nullptr;
};
}  // namespace

CvodeIntegrator::CvodeIntegrator(int size, OdeRightHandSide rhs, const IntegratorSettings& settings)
    : SundialsIntegrator(std::make_unique<CvodeImpl>(size, std::move(rhs), settings)) {}

}  // namespace idlearn
