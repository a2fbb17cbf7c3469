#include "solvers/arkode_explicit_integrator.h"

#include <arkode/arkode_erkstep.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

namespace idlearn {

namespace {
constexpr const char* kMethod = "ARKODE ERKStep (Dormand-Prince 5(4))";
constexpr std::size_t kMessageCapacity = 512;

std::string FlagName(int flag) {
  // SUNDIALS returns a malloc'ed string.
  char* name = ERKStepGetReturnFlagName(flag);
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

struct ArkodeExplicitIntegrator::Impl {
  int size = 0;
  OdeRightHandSide rhs;
  SUNContext context = nullptr;
  N_Vector y = nullptr;
  void* memory = nullptr;

  double time_sec = 0.0;
  double step_hint_sec = 0.0;  // 0: no estimate yet, ARKODE chooses the first step
  bool restarted = true;

  std::int64_t retired_steps = 0;  // steps counted before ERKStepReset cleared ARKODE's counter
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
    if (memory != nullptr) ERKStepFree(&memory);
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
    // A false return is recoverable (ARKODE retries with a smaller step); an exception is not.
    return self->rhs_exception[0] == '\0' ? 1 : -1;
  }

  static void ErrorHandler(int error_code, const char* /*module*/, const char* function, char* message,
                           void* user_data) {
    if (error_code >= 0) return;  // warnings are not reported
    auto* self = static_cast<Impl*>(user_data);
    std::snprintf(self->sundials_message, kMessageCapacity, "%s: %s", function, message);
  }

  void Check(int flag, const char* call) const {
    if (flag < 0) {
      throw std::runtime_error(std::string(kMethod) + ": " + call + " failed with " + FlagName(flag) +
                               (sundials_message[0] != '\0' ? std::string(": ") + sundials_message : ""));
    }
  }

  // ERKStep allocates its stage vectors and interpolation data lazily, in the first ERKStepEvolve() after
  // creation; one step of x' = 0 does it here so that Reset() and IntegrateTo() never allocate.
  void WarmUp() {
    warming_up = true;
    Check(ERKStepSetInitStep(memory, 1.0), "ERKStepSetInitStep");
    Check(ERKStepSetStopTime(memory, 1.0), "ERKStepSetStopTime");
    sunrealtype t_reached = 0.0;
    Check(ERKStepEvolve(memory, 1.0, y, &t_reached, ARK_NORMAL), "ERKStepEvolve (warm-up)");
    Check(ERKStepSetInitStep(memory, 0.0), "ERKStepSetInitStep");
    N_VConst(0.0, y);
    Check(ERKStepReset(memory, 0.0, y), "ERKStepReset");
    warming_up = false;
    retired_steps = -CurrentSteps();  // statistics start at zero
  }

  std::int64_t CurrentSteps() const {
    long steps = 0;
    ERKStepGetNumSteps(memory, &steps);
    return steps;
  }

  [[noreturn]] void ThrowIntegrationFailure(int flag, double t_final_sec) const {
    sunrealtype t_reached = time_sec;
    ERKStepGetCurrentTime(memory, &t_reached);
    std::string message =
        std::string(kMethod) + " failed with " + FlagName(flag) + " at t = " + std::to_string(t_reached) +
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

ArkodeExplicitIntegrator::ArkodeExplicitIntegrator(int size, OdeRightHandSide rhs, const IntegratorSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  if (size < 1) {
    throw std::invalid_argument("ArkodeExplicitIntegrator: size = " + std::to_string(size) + " must be >= 1");
  }
  if (!rhs) throw std::invalid_argument("ArkodeExplicitIntegrator: rhs must be a callable right-hand side");
  Impl& impl = *impl_;
  impl.size = size;
  impl.rhs = std::move(rhs);
  if (SUNContext_Create(nullptr, &impl.context) != 0) {
    throw std::runtime_error(std::string(kMethod) + ": SUNContext_Create failed");
  }
  impl.y = NewSerialVector(size, impl.context, kMethod);
  N_VConst(0.0, impl.y);
  impl.memory = ERKStepCreate(&Impl::Rhs, 0.0, impl.y, impl.context);
  if (impl.memory == nullptr) throw std::runtime_error(std::string(kMethod) + ": ERKStepCreate failed");
  impl.Check(ERKStepSetErrHandlerFn(impl.memory, &Impl::ErrorHandler, &impl), "ERKStepSetErrHandlerFn");
  impl.Check(ERKStepSetUserData(impl.memory, &impl), "ERKStepSetUserData");
  impl.Check(ERKStepSetTableNum(impl.memory, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
  impl.Check(ERKStepSStolerances(impl.memory, settings.relative_tolerance, settings.absolute_tolerance),
             "ERKStepSStolerances");
  impl.Check(ERKStepSetMaxNumSteps(impl.memory, settings.max_steps_per_interval), "ERKStepSetMaxNumSteps");
  impl.WarmUp();
}

ArkodeExplicitIntegrator::~ArkodeExplicitIntegrator() = default;

void ArkodeExplicitIntegrator::Reset(double t0_sec, const double* x0) {
  Impl& impl = *impl_;
  std::copy(x0, x0 + impl.size, N_VGetArrayPointer(impl.y));
  const std::int64_t steps_before = impl.CurrentSteps();
  impl.sundials_message[0] = '\0';
  impl.Check(ERKStepReset(impl.memory, t0_sec, impl.y), "ERKStepReset");
  // Keep the cumulative count whether or not the reset cleared ARKODE's counter.
  impl.retired_steps += steps_before - impl.CurrentSteps();
  impl.time_sec = t0_sec;
  impl.restarted = true;
  ++impl.resets;
}

void ArkodeExplicitIntegrator::IntegrateTo(double t_final_sec, double* x) {
  Impl& impl = *impl_;
  if (!(t_final_sec > impl.time_sec)) {
    throw std::invalid_argument(std::string(kMethod) + ": IntegrateTo(t_final_sec = " + std::to_string(t_final_sec) +
                                ") must lie after the current time " + std::to_string(impl.time_sec) + " s");
  }
  impl.rhs_failed = false;
  impl.rhs_exception[0] = '\0';
  impl.sundials_message[0] = '\0';
  // ARKODE clears the stop time once reached, so set it for every interval.
  impl.Check(ERKStepSetStopTime(impl.memory, t_final_sec), "ERKStepSetStopTime");
  if (impl.restarted) {
    const double interval_sec = t_final_sec - impl.time_sec;
    const double hint_sec = impl.step_hint_sec > 0.0 ? std::min(impl.step_hint_sec, interval_sec) : 0.0;
    impl.Check(ERKStepSetInitStep(impl.memory, hint_sec), "ERKStepSetInitStep");
  }
  sunrealtype t_reached = impl.time_sec;
  const int flag = ERKStepEvolve(impl.memory, t_final_sec, impl.y, &t_reached, ARK_NORMAL);
  if (flag < 0) impl.ThrowIntegrationFailure(flag, t_final_sec);
  impl.time_sec = t_final_sec;
  impl.restarted = false;
  sunrealtype next_step_sec = 0.0;
  if (ERKStepGetCurrentStep(impl.memory, &next_step_sec) == ARK_SUCCESS && next_step_sec > 0.0) {
    impl.step_hint_sec = next_step_sec;
  }
  const double* y = N_VGetArrayPointer(impl.y);
  std::copy(y, y + impl.size, x);
}

int ArkodeExplicitIntegrator::size() const { return impl_->size; }

IntegratorStatistics ArkodeExplicitIntegrator::statistics() const {
  IntegratorStatistics statistics;
  statistics.steps = impl_->retired_steps + impl_->CurrentSteps();
  statistics.rhs_evaluations = impl_->rhs_evaluations;
  statistics.resets = impl_->resets;
  return statistics;
}

}  // namespace idlearn
