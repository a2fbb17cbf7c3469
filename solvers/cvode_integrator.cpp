#include "solvers/cvode_integrator.h"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

namespace idlearn {

namespace {
constexpr std::size_t kMessageCapacity = 512;

std::string FlagName(int flag) {
  // SUNDIALS returns a malloc'ed string.
  char* name = CVodeGetReturnFlagName(flag);
  std::string result = name != nullptr ? name : "unknown flag";
  std::free(name);
  return result + " (" + std::to_string(flag) + ")";
}

// libSimTKmath.so exports the N_VNew_Serial of an old bundled SUNDIALS whose vectors have another
// operation table. Taking the address of N_VGetVectorID_Serial (SUNDIALS 6 only, same object file as
// N_VNew_Serial) makes the linker use the SUNDIALS 6 serial vector from the static archive; the
// comparison detects a link in which the old constructor still won.
N_Vector NewSerialVector(int size, SUNContext context, const std::string& method) {
  N_Vector vector = N_VNew_Serial(size, context);
  if (vector == nullptr) throw std::runtime_error(method + ": N_VNew_Serial failed");
  if (vector->ops == nullptr || vector->ops->nvgetvectorid != &N_VGetVectorID_Serial) {
    throw std::runtime_error(method +
                             ": N_VNew_Serial is not SUNDIALS 6's (an older SUNDIALS, e.g. libSimTKmath's, was "
                             "linked first; link the SUNDIALS static libraries before Simbody)");
  }
  return vector;
}
}  // namespace

struct CvodeIntegrator::Impl {
  int size = 0;
  bool bdf = false;
  const char* method = "";
  OdeRightHandSide rhs;
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  N_Vector error_weights = nullptr;  // BDF: scratch of the difference-quotient Jacobian
  SUNMatrix jacobian = nullptr;
  SUNLinearSolver linear_solver = nullptr;
  SUNNonlinearSolver nonlinear_solver = nullptr;
  void* memory = nullptr;

  double time_sec = 0.0;

  std::int64_t retired_steps = 0;  // steps counted before CVodeReInit cleared CVODE's counter
  std::int64_t rhs_evaluations = 0;
  std::int64_t resets = 0;

  // While true the right-hand side is x' = 0 and the user's function is not called (see WarmUp()).
  bool warming_up = false;

  // Failure reports of the current IntegrateTo(), kept without allocating.
  bool rhs_failed = false;
  double rhs_failure_time_sec = 0.0;
  char rhs_exception[kMessageCapacity] = {};
  char sundials_message[kMessageCapacity] = {};

  ~Impl() {
    // CVodeFree detaches the solvers; they are freed afterwards.
    if (memory != nullptr) CVodeFree(&memory);
    if (nonlinear_solver != nullptr) SUNNonlinSolFree(nonlinear_solver);
    if (linear_solver != nullptr) SUNLinSolFree(linear_solver);
    if (jacobian != nullptr) SUNMatDestroy(jacobian);
    if (error_weights != nullptr) N_VDestroy(error_weights);
    if (y != nullptr) N_VDestroy(y);
    if (context != nullptr) SUNContext_Free(&context);
  }

  static int Rhs(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
    auto* self = static_cast<Impl*>(user_data);
    if (self->warming_up) {
      N_VConst(0.0, ydot);
      return 0;
    }
    ++self->rhs_evaluations;
    try {
      if (self->rhs(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot))) return 0;
    } catch (const std::exception& e) {
      std::snprintf(self->rhs_exception, kMessageCapacity, "%s", e.what());
    } catch (...) {
      std::snprintf(self->rhs_exception, kMessageCapacity, "unknown exception");
    }
    self->rhs_failed = true;
    self->rhs_failure_time_sec = t;
    // A false return is recoverable (CVODE retries with a smaller step); an exception is not.
    return self->rhs_exception[0] == '\0' ? 1 : -1;
  }

  // Dense difference-quotient Jacobian with CVODE's own increments (CVODE's built-in one allocates a
  // vector header per evaluation): column j is (f(t, y + inc_j e_j) - f(t, y)) / inc_j with
  // inc_j = max(sqrt(uround) |y_j|, min_inc / ewt_j), min_inc = 1000 |h| uround N ||f||_wrms (1 if f = 0).
  static int DifferenceQuotientJacobian(sunrealtype t, N_Vector y, N_Vector fy, SUNMatrix jacobian, void* user_data,
                                        N_Vector tmp1, N_Vector /*tmp2*/, N_Vector /*tmp3*/) {
    auto* self = static_cast<Impl*>(user_data);
    const int n = self->size;
    double* y_data = N_VGetArrayPointer(y);
    const double* f_data = N_VGetArrayPointer(fy);
    const double* f_perturbed = N_VGetArrayPointer(tmp1);
    int flag = CVodeGetErrWeights(self->memory, self->error_weights);
    if (flag != CV_SUCCESS) return -1;
    const double* weights = N_VGetArrayPointer(self->error_weights);
    sunrealtype h = 0.0;
    CVodeGetCurrentStep(self->memory, &h);
    double sum_squares = 0.0;
    for (int i = 0; i < n; ++i) sum_squares += (f_data[i] * weights[i]) * (f_data[i] * weights[i]);
    const double f_norm = std::sqrt(sum_squares / n);
    const double root_roundoff = std::sqrt(SUN_UNIT_ROUNDOFF);
    const double min_increment = f_norm != 0.0 ? 1000.0 * std::abs(h) * SUN_UNIT_ROUNDOFF * n * f_norm : 1.0;
    for (int j = 0; j < n; ++j) {
      const double y_saved = y_data[j];
      const double increment = std::max(root_roundoff * std::abs(y_saved), min_increment / weights[j]);
      y_data[j] = y_saved + increment;
      flag = Rhs(t, y, tmp1, user_data);
      y_data[j] = y_saved;
      if (flag != 0) return flag;
      double* column = SUNDenseMatrix_Column(jacobian, j);
      const double inverse = 1.0 / increment;
      for (int i = 0; i < n; ++i) column[i] = (f_perturbed[i] - f_data[i]) * inverse;
    }
    return 0;
  }

  static void ErrorHandler(int error_code, const char* /*module*/, const char* function, char* message,
                           void* user_data) {
    if (error_code >= 0) return;  // warnings are not reported
    auto* self = static_cast<Impl*>(user_data);
    std::snprintf(self->sundials_message, kMessageCapacity, "%s: %s", function, message);
  }

  void Check(int flag, const char* call) const {
    if (flag < 0) {
      throw std::runtime_error(std::string(method) + ": " + call + " failed with " + FlagName(flag) +
                               (sundials_message[0] != '\0' ? std::string(": ") + sundials_message : ""));
    }
  }

  // CVODE sets up its linear solver (and clones the Jacobian matrix) lazily, in the first CVode() call
  // after creation; one step of x' = 0 does it here so that Reset() and IntegrateTo() never allocate.
  void WarmUp() {
    warming_up = true;
    Check(CVodeSetStopTime(memory, 1.0), "CVodeSetStopTime");
    sunrealtype t_reached = 0.0;
    Check(CVode(memory, 1.0, y, &t_reached, CV_NORMAL), "CVode (warm-up)");
    N_VConst(0.0, y);
    Check(CVodeReInit(memory, 0.0, y), "CVodeReInit");
    warming_up = false;
    retired_steps = -CurrentSteps();  // statistics start at zero
  }

  std::int64_t CurrentSteps() const {
    long steps = 0;
    CVodeGetNumSteps(memory, &steps);
    return steps;
  }

  [[noreturn]] void ThrowIntegrationFailure(int flag, double t_final_sec) const {
    sunrealtype t_reached = time_sec;
    CVodeGetCurrentTime(memory, &t_reached);
    std::string message =
        std::string(method) + " failed with " + FlagName(flag) + " at t = " + std::to_string(t_reached) +
        " s while integrating from t = " + std::to_string(time_sec) + " s to t = " + std::to_string(t_final_sec) + " s";
    if (sundials_message[0] != '\0') message += " (" + std::string(sundials_message) + ")";
    if (rhs_exception[0] != '\0') {
      message += "; the right-hand side threw at t = " + std::to_string(rhs_failure_time_sec) + " s: " + rhs_exception;
    } else if (rhs_failed) {
      message += "; the right-hand side returned false at t = " + std::to_string(rhs_failure_time_sec) + " s";
    }
    throw std::runtime_error(message);
  }
};

CvodeIntegrator::CvodeIntegrator(int size, OdeRightHandSide rhs, const IntegratorSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  if (size < 1) {
    throw std::invalid_argument("CvodeIntegrator: size = " + std::to_string(size) + " must be >= 1");
  }
  if (!rhs) throw std::invalid_argument("CvodeIntegrator: rhs must be a callable right-hand side");
  if (settings.kind != IntegratorKind::kCvodeAdams && settings.kind != IntegratorKind::kCvodeBdf) {
    throw std::invalid_argument("CvodeIntegrator: settings.kind = \"" + IntegratorKindName(settings.kind) +
                                "\" is not a CVODE method; allowed are \"cvode_adams\", \"cvode_bdf\"");
  }
  Impl& impl = *impl_;
  impl.size = size;
  impl.bdf = settings.kind == IntegratorKind::kCvodeBdf;
  impl.method = impl.bdf ? "CVODE BDF (Newton, dense)" : "CVODE Adams (fixed point)";
  impl.rhs = std::move(rhs);
  const std::string method = impl.method;
  if (SUNContext_Create(nullptr, &impl.context) != 0) throw std::runtime_error(method + ": SUNContext_Create failed");
  impl.y = NewSerialVector(size, impl.context, method);
  N_VConst(0.0, impl.y);
  impl.memory = CVodeCreate(impl.bdf ? CV_BDF : CV_ADAMS, impl.context);
  if (impl.memory == nullptr) throw std::runtime_error(method + ": CVodeCreate failed");
  impl.Check(CVodeSetErrHandlerFn(impl.memory, &Impl::ErrorHandler, &impl), "CVodeSetErrHandlerFn");
  impl.Check(CVodeInit(impl.memory, &Impl::Rhs, 0.0, impl.y), "CVodeInit");
  impl.Check(CVodeSetUserData(impl.memory, &impl), "CVodeSetUserData");
  impl.Check(CVodeSStolerances(impl.memory, settings.relative_tolerance, settings.absolute_tolerance),
             "CVodeSStolerances");
  impl.Check(CVodeSetMaxNumSteps(impl.memory, settings.max_steps_per_interval), "CVodeSetMaxNumSteps");
  if (impl.bdf) {
    // Newton iteration is CVODE's default nonlinear solver; the Jacobian is a difference quotient.
    impl.jacobian = SUNDenseMatrix(size, size, impl.context);
    if (impl.jacobian == nullptr) throw std::runtime_error(method + ": SUNDenseMatrix failed");
    impl.linear_solver = SUNLinSol_Dense(impl.y, impl.jacobian, impl.context);
    if (impl.linear_solver == nullptr) throw std::runtime_error(method + ": SUNLinSol_Dense failed");
    impl.Check(CVodeSetLinearSolver(impl.memory, impl.linear_solver, impl.jacobian), "CVodeSetLinearSolver");
    impl.error_weights = N_VClone(impl.y);
    if (impl.error_weights == nullptr) throw std::runtime_error(method + ": N_VClone failed");
    impl.Check(CVodeSetJacFn(impl.memory, &Impl::DifferenceQuotientJacobian), "CVodeSetJacFn");
  } else {
    impl.nonlinear_solver = SUNNonlinSol_FixedPoint(impl.y, 0, impl.context);
    if (impl.nonlinear_solver == nullptr) throw std::runtime_error(method + ": SUNNonlinSol_FixedPoint failed");
    impl.Check(CVodeSetNonlinearSolver(impl.memory, impl.nonlinear_solver), "CVodeSetNonlinearSolver");
  }
  impl.WarmUp();
}

CvodeIntegrator::~CvodeIntegrator() = default;

void CvodeIntegrator::Reset(double t0_sec, const double* x0) {
  Impl& impl = *impl_;
  std::copy(x0, x0 + impl.size, N_VGetArrayPointer(impl.y));
  const std::int64_t steps_before = impl.CurrentSteps();
  impl.sundials_message[0] = '\0';
  impl.Check(CVodeReInit(impl.memory, t0_sec, impl.y), "CVodeReInit");
  // CVodeReInit clears CVODE's counters; keep the cumulative count.
  impl.retired_steps += steps_before - impl.CurrentSteps();
  impl.time_sec = t0_sec;
  ++impl.resets;
}

void CvodeIntegrator::IntegrateTo(double t_final_sec, double* x) {
  Impl& impl = *impl_;
  if (!(t_final_sec > impl.time_sec)) {
    throw std::invalid_argument(std::string(impl.method) +
                                ": IntegrateTo(t_final_sec = " + std::to_string(t_final_sec) +
                                ") must lie after the current time " + std::to_string(impl.time_sec) + " s");
  }
  impl.rhs_failed = false;
  impl.rhs_exception[0] = '\0';
  impl.sundials_message[0] = '\0';
  impl.Check(CVodeSetStopTime(impl.memory, t_final_sec), "CVodeSetStopTime");
  sunrealtype t_reached = impl.time_sec;
  const int flag = CVode(impl.memory, t_final_sec, impl.y, &t_reached, CV_NORMAL);
  if (flag < 0) impl.ThrowIntegrationFailure(flag, t_final_sec);
  impl.time_sec = t_final_sec;
  const double* y = N_VGetArrayPointer(impl.y);
  std::copy(y, y + impl.size, x);
}

int CvodeIntegrator::size() const { return impl_->size; }

IntegratorStatistics CvodeIntegrator::statistics() const {
  IntegratorStatistics statistics;
  statistics.steps = impl_->retired_steps + impl_->CurrentSteps();
  statistics.rhs_evaluations = impl_->rhs_evaluations;
  statistics.resets = impl_->resets;
  return statistics;
}

}  // namespace idlearn
