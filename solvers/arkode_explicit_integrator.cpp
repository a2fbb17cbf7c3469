#include "solvers/arkode_explicit_integrator.h"

#include <arkode/arkode_erkstep.h>

#include <algorithm>
#include <memory>
#include <utility>

#include "solvers/sundials_support.h"

namespace idlearn {

namespace {
constexpr const char* kMethod = "ARKODE ERKStep (Dormand-Prince 5(4))";

constexpr sundials_support::PackageFunctions kErkStepFunctions = {
    /*get_return_flag_name=*/&ERKStepGetReturnFlagName,
    /*get_num_steps=*/&ERKStepGetNumSteps,
    /*get_current_time=*/&ERKStepGetCurrentTime,
    /*free_memory=*/&ERKStepFree,
    /*restart=*/&ERKStepReset,
    /*restart_name=*/"ERKStepReset",
    /*set_stop_time=*/&ERKStepSetStopTime,
    /*set_stop_time_name=*/"ERKStepSetStopTime",
    /*evolve=*/&ERKStepEvolve,
    /*evolve_normal_task=*/ARK_NORMAL,
};

// The ERKStep method: creation and configuration, and the initial step of each interval.
class ErkStepImpl final : public sundials_support::IntegratorBase {
 public:
  ErkStepImpl(int size, OdeRightHandSide rhs, const IntegratorSettings& settings) {
    sundials_support::RequireValidArguments("ArkodeExplicitIntegrator", size, rhs);
    CreateContextAndState(kMethod, kErkStepFunctions, size, std::move(rhs));
    AdoptMemory(ERKStepCreate(&RightHandSide, 0.0, state(), context()), "ERKStepCreate");
    Check(ERKStepSetErrHandlerFn(memory(), &ErrorHandler, callback_data()), "ERKStepSetErrHandlerFn");
    Check(ERKStepSetUserData(memory(), callback_data()), "ERKStepSetUserData");
    Check(ERKStepSetTableNum(memory(), ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
    Check(ERKStepSStolerances(memory(), settings.relative_tolerance, settings.absolute_tolerance),
          "ERKStepSStolerances");
    Check(ERKStepSetMaxNumSteps(memory(), settings.max_steps_per_interval), "ERKStepSetMaxNumSteps");
    WarmUp();
  }

  void Reset(double t0_sec, const double* x0) override {
    Restart(t0_sec, x0);
    restarted_ = true;
  }

  void IntegrateTo(double t_final_sec, double* x) override {
    BeginInterval(t_final_sec);
    if (restarted_) {
      const double interval_sec = t_final_sec - time_sec();
      const double hint_sec = step_hint_sec_ > 0.0 ? std::min(step_hint_sec_, interval_sec) : 0.0;
      Check(ERKStepSetInitStep(memory(), hint_sec), "ERKStepSetInitStep");
    }
    EvolveTo(t_final_sec, x);
    restarted_ = false;
    sunrealtype next_step_sec = 0.0;
    if (ERKStepGetCurrentStep(memory(), &next_step_sec) == ARK_SUCCESS && next_step_sec > 0.0) {
      step_hint_sec_ = next_step_sec;
    }
  }

 private:
  // ERKStep allocates its stage vectors and interpolation data lazily, in the first ERKStepEvolve() after
  // creation; one step of x' = 0 does it here so that Reset() and IntegrateTo() never allocate.
  void WarmUp() {
    BeginWarmUp();
    Check(ERKStepSetInitStep(memory(), 1.0), "ERKStepSetInitStep");
    Check(ERKStepSetStopTime(memory(), 1.0), "ERKStepSetStopTime");
    sunrealtype t_reached = 0.0;
    Check(ERKStepEvolve(memory(), 1.0, state(), &t_reached, ARK_NORMAL), "ERKStepEvolve (warm-up)");
    Check(ERKStepSetInitStep(memory(), 0.0), "ERKStepSetInitStep");
    EndWarmUp();
  }

  double step_hint_sec_ = 0.0;  // 0: no estimate yet, ARKODE chooses the first step
  bool restarted_ = true;
};
}  // namespace

ArkodeExplicitIntegrator::ArkodeExplicitIntegrator(int size, OdeRightHandSide rhs, const IntegratorSettings& settings)
    : SundialsIntegrator(std::make_unique<ErkStepImpl>(size, std::move(rhs), settings)) {}

}  // namespace idlearn
