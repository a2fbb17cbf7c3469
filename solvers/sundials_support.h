#pragma once
/// @file
/// INTERNAL to solvers/: shared SUNDIALS plumbing of the integrator wrappers; includes SUNDIALS headers, so it
/// is included only by solvers/*.cpp, never by a header.

#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sundials/sundials_types.h>

#include <cstddef>
#include <cstdint>

#include "solvers/ode_integrator.h"

namespace idlearn {
namespace sundials_support {

/// The entry points of one SUNDIALS package (ARKODE's ERKStep or CVODE) that IntegratorBase calls; both
/// packages give them the same signatures. The names are those of the functions, for error messages.
struct PackageFunctions {
  char* (*get_return_flag_name)(long flag);  ///< returns a malloc'ed string
  int (*get_num_steps)(void* memory, long* steps);
  int (*get_current_time)(void* memory, sunrealtype* time);
  void (*free_memory)(void** memory);
  int (*restart)(void* memory, sunrealtype t0, N_Vector y0);  ///< restarts the method (no history is reused)
  const char* restart_name;
  int (*set_stop_time)(void* memory, sunrealtype t_stop);
  const char* set_stop_time_name;
  int (*evolve)(void* memory, sunrealtype t_out, N_Vector y_out, sunrealtype* t_reached, int task);
  int evolve_normal_task;  ///< ARK_NORMAL or CV_NORMAL
};

/// Throws std::invalid_argument, prefixed with `class_name`, unless `size` >= 1 and `rhs` is callable.
void RequireValidArguments(const char* class_name, int size, const OdeRightHandSide& rhs);

/// What the integrator wrappers share: the SUNContext, the serial state vector, the package memory, the
/// user's right-hand side with its trampoline, SUNDIALS' error messages, the failure reports of the current
/// interval, the current time and the cumulative statistics. SundialsIntegrator owns one and forwards to it.
/// A wrapper's Impl derives from it, creates the package memory and configures it in its constructor; an Impl
/// that attaches further SUNDIALS objects (solvers, matrices) calls FreeMemory() before freeing them, in its
/// destructor and if its constructor throws. Restart(), BeginInterval(), EvolveTo(), Reset() and IntegrateTo()
/// do not allocate unless they throw.
class IntegratorBase {
 public:
  /// Capacity of the stored messages, including the terminating '\0'.
  static constexpr std::size_t kMessageCapacity = 512;

  IntegratorBase() = default;
  /// Frees the package memory, the state vector and the context, in this order.
  virtual ~IntegratorBase();
  IntegratorBase(const IntegratorBase&) = delete;
  IntegratorBase& operator=(const IntegratorBase&) = delete;

  /// SundialsIntegrator::Reset(): Restart(); an Impl with state of its own extends it.
  virtual void Reset(double t0_sec, const double* x0);
  /// SundialsIntegrator::IntegrateTo(): BeginInterval(), then EvolveTo(); an Impl may extend it.
  virtual void IntegrateTo(double t_final_sec, double* x);

  /// Names the method `method` (a string literal, the prefix of every error message), keeps `package` and `rhs`,
  /// and creates the context and a zero state vector of `size` states. Throws std::runtime_error on failure.
  void CreateContextAndState(const char* method, const PackageFunctions& package, int size, OdeRightHandSide rhs);
  /// Takes ownership of the package memory returned by `create_call`; throws std::runtime_error if it is null.
  void AdoptMemory(void* memory, const char* create_call);
  /// Frees the package memory now (the destructor does it otherwise).
  void FreeMemory();
  /// Returns `object`, or throws std::runtime_error naming the method and `create_call` if it is null.
  template <typename Pointer>
  Pointer RequireCreated(Pointer object, const char* create_call) const {
    if (object == nullptr) ThrowCreationFailure(create_call);
    return object;
  }

  /// Pointer to register as the package's user data and error-handler data; the callbacks below expect it.
  void* callback_data() { return this; }
  /// Right-hand-side callback: x' = 0 during the warm-up, the user's function otherwise, with its failures
  /// recorded (false is recoverable, return 1; an exception is not, return -1).
  static int RightHandSide(sunrealtype t, N_Vector y, N_Vector ydot, void* callback_data);
  /// Error-handler callback: keeps the last error message (warnings are ignored) without allocating.
  static void ErrorHandler(int error_code, const char* module, const char* function, char* message,
                           void* callback_data);

  /// Throws std::runtime_error naming the method, `call`, the flag and SUNDIALS' message if `flag` < 0.
  void Check(int flag, const char* call) const;

  /// From here until EndWarmUp() the right-hand side is x' = 0 and the user's function is not called.
  void BeginWarmUp();
  /// Ends the warm-up: restarts the method at t = 0 from x = 0 and starts the statistics at zero.
  void EndWarmUp();

  /// Restarts the method at `t0_sec` from `x0` (size() states), keeping the cumulative step count.
  void Restart(double t0_sec, const double* x0);
  /// Starts an interval to `t_final_sec`: throws std::invalid_argument unless it lies after the current time,
  /// clears the failure reports and sets the package's stop time to it.
  void BeginInterval(double t_final_sec);
  /// Integrates to `t_final_sec` (after BeginInterval()) and writes the state into `x`. Throws
  /// std::runtime_error naming the method, the flag, the times and the right-hand side's failure, if any.
  void EvolveTo(double t_final_sec, double* x);

  /// Cumulative counters since construction.
  IntegratorStatistics Statistics() const;

  int size() const { return size_; }
  SUNContext context() const { return context_; }
  N_Vector state() const { return state_; }
  void* memory() const { return memory_; }
  double time_sec() const { return time_sec_; }

 private:
  [[noreturn]] void ThrowCreationFailure(const char* create_call) const;
  [[noreturn]] void ThrowIntegrationFailure(int flag, double t_final_sec) const;
  std::int64_t CurrentSteps() const;

  const char* method_ = "";
  PackageFunctions package_ = {};
  int size_ = 0;
  OdeRightHandSide rhs_;
  SUNContext context_ = nullptr;
  N_Vector state_ = nullptr;
  void* memory_ = nullptr;

  double time_sec_ = 0.0;

  std::int64_t retired_steps_ = 0;  // steps counted before a restart cleared the package's counter
  std::int64_t rhs_evaluations_ = 0;
  std::int64_t resets_ = 0;

  bool warming_up_ = false;

  // Failure reports of the current interval, kept without allocating.
  bool rhs_failed_ = false;
  double rhs_failure_time_sec_ = 0.0;
  char rhs_exception_[kMessageCapacity] = {};
  char sundials_message_[kMessageCapacity] = {};
};

}  // namespace sundials_support
}  // namespace idlearn
