#include "solvers/sundials_support.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

namespace idlearn {
namespace sundials_support {

namespace {

std::string FlagName(const PackageFunctions& package, int flag) {
  char* name = package.get_return_flag_name(flag);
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

void RequireValidArguments(const char* class_name, int size, const OdeRightHandSide& rhs) {
  if (size < 1) {
    throw std::invalid_argument(std::string(class_name) + ": size = " + std::to_string(size) + " must be >= 1");
  }
  if (!rhs) throw std::invalid_argument(std::string(class_name) + ": rhs must be a callable right-hand side");
}

IntegratorBase::~IntegratorBase() {
  FreeMemory();
  if (state_ != nullptr) N_VDestroy(state_);
  if (context_ != nullptr) SUNContext_Free(&context_);
}

void IntegratorBase::Reset(double t0_sec, const double* x0) { Restart(t0_sec, x0); }

void IntegratorBase::IntegrateTo(double t_final_sec, double* x) {
  BeginInterval(t_final_sec);
  EvolveTo(t_final_sec, x);
}

void IntegratorBase::CreateContextAndState(const char* method, const PackageFunctions& package, int size,
                                           OdeRightHandSide rhs) {
  method_ = method;
  package_ = package;
  size_ = size;
  rhs_ = std::move(rhs);
  if (SUNContext_Create(nullptr, &context_) != 0) {
    throw std::runtime_error(std::string(method_) + ": SUNContext_Create failed");
  }
  state_ = NewSerialVector(size, context_, method_);
  N_VConst(0.0, state_);
}

void IntegratorBase::AdoptMemory(void* memory, const char* create_call) {
  memory_ = RequireCreated(memory, create_call);
}

void IntegratorBase::FreeMemory() {
  if (memory_ != nullptr) package_.free_memory(&memory_);
}

int IntegratorBase::RightHandSide(sunrealtype t, N_Vector y, N_Vector ydot, void* callback_data) {
  auto* self = static_cast<IntegratorBase*>(callback_data);
  if (self->warming_up_) {
    N_VConst(0.0, ydot);
    return 0;
  }
  ++self->rhs_evaluations_;
  try {
    if (self->rhs_(t, N_VGetArrayPointer(y), N_VGetArrayPointer(ydot))) return 0;
  } catch (const std::exception& e) {
    std::snprintf(self->rhs_exception_, kMessageCapacity, "%s", e.what());
  } catch (...) {
    std::snprintf(self->rhs_exception_, kMessageCapacity, "unknown exception");
  }
  self->rhs_failed_ = true;
  self->rhs_failure_time_sec_ = t;
  // A false return is recoverable (the package may retry with a smaller step); an exception is not.
  return self->rhs_exception_[0] == '\0' ? 1 : -1;
}

void IntegratorBase::ErrorHandler(int error_code, const char* /*module*/, const char* function, char* message,
                                  void* callback_data) {
  if (error_code >= 0) return;  // warnings are not reported
  auto* self = static_cast<IntegratorBase*>(callback_data);
  std::snprintf(self->sundials_message_, kMessageCapacity, "%s: %s", function, message);
}

void IntegratorBase::Check(int flag, const char* call) const {
  if (flag < 0) {
    throw std::runtime_error(std::string(method_) + ": " + call + " failed with " + FlagName(package_, flag) +
                             (sundials_message_[0] != '\0' ? std::string(": ") + sundials_message_ : ""));
  }
}

void IntegratorBase::BeginWarmUp() { warming_up_ = true; }

void IntegratorBase::EndWarmUp() {
  N_VConst(0.0, state_);
  Check(package_.restart(memory_, 0.0, state_), package_.restart_name);
  warming_up_ = false;
  retired_steps_ = -CurrentSteps();  // statistics start at zero
}

void IntegratorBase::Restart(double t0_sec, const double* x0) {
  std::copy(x0, x0 + size_, N_VGetArrayPointer(state_));
  const std::int64_t steps_before = CurrentSteps();
  sundials_message_[0] = '\0';
  Check(package_.restart(memory_, t0_sec, state_), package_.restart_name);
  // Keep the cumulative count whether or not the restart cleared the package's counter.
  retired_steps_ += steps_before - CurrentSteps();
  time_sec_ = t0_sec;
  ++resets_;
}

void IntegratorBase::BeginInterval(double t_final_sec) {
  if (!(t_final_sec > time_sec_)) {
    throw std::invalid_argument(std::string(method_) + ": IntegrateTo(t_final_sec = " + std::to_string(t_final_sec) +
                                ") must lie after the current time " + std::to_string(time_sec_) + " s");
  }
  rhs_failed_ = false;
  rhs_exception_[0] = '\0';
  sundials_message_[0] = '\0';
  // ARKODE clears the stop time once reached, so it is set for every interval.
  Check(package_.set_stop_time(memory_, t_final_sec), package_.set_stop_time_name);
}

void IntegratorBase::EvolveTo(double t_final_sec, double* x) {
  sunrealtype t_reached = time_sec_;
  const int flag = package_.evolve(memory_, t_final_sec, state_, &t_reached, package_.evolve_normal_task);
  if (flag < 0) ThrowIntegrationFailure(flag, t_final_sec);
  time_sec_ = t_final_sec;
  const double* y = N_VGetArrayPointer(state_);
  std::copy(y, y + size_, x);
}

IntegratorStatistics IntegratorBase::Statistics() const {
  IntegratorStatistics statistics;
  statistics.steps = retired_steps_ + CurrentSteps();
  statistics.rhs_evaluations = rhs_evaluations_;
  statistics.resets = resets_;
  return statistics;
}

void IntegratorBase::ThrowCreationFailure(const char* create_call) const {
  throw std::runtime_error(std::string(method_) + ": " + create_call + " failed");
}

void IntegratorBase::ThrowIntegrationFailure(int flag, double t_final_sec) const {
  sunrealtype t_reached = time_sec_;
  package_.get_current_time(memory_, &t_reached);
  std::string message =
      std::string(method_) + " failed with " + FlagName(package_, flag) + " at t = " + std::to_string(t_reached) +
      " s while integrating from t = " + std::to_string(time_sec_) + " s to t = " + std::to_string(t_final_sec) + " s";
  if (sundials_message_[0] != '\0') message += " (" + std::string(sundials_message_) + ")";
  if (rhs_exception_[0] != '\0') {
    message += "; the right-hand side threw at t = " + std::to_string(rhs_failure_time_sec_) + " s: " + rhs_exception_;
  } else if (rhs_failed_) {
    message += "; the right-hand side returned false at t = " + std::to_string(rhs_failure_time_sec_) + " s";
  }
  throw std::runtime_error(message);
}

std::int64_t IntegratorBase::CurrentSteps() const {
  long steps = 0;
  package_.get_num_steps(memory_, &steps);
  return steps;
}

}  // namespace sundials_support
}  // namespace idlearn
