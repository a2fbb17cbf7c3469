#include "solvers/arkode_explicit_integrator.h"

#include <arkode/arkode_erkstep.h>

#include <algorithm>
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
}  // namespace

struct ArkodeExplicitIntegrator::Impl : sundials_support::IntegratorBase {
  double step_hint_sec = 0.0;  // 0: no estimate yet, ARKODE chooses the first step
  bool restarted = true;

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
};

ArkodeExplicitIntegrator::ArkodeExplicitIntegrator(int size, OdeRightHandSide rhs, const IntegratorSettings& settings)
    : impl_(std::make_unique<Impl>()) {
  sundials_support::RequireValidArguments("ArkodeExplicitIntegrator", size, rhs);
  Impl& impl = *impl_;
  impl.CreateContextAndState(kMethod, kErkStepFunctions, size, std::move(rhs));
  impl.AdoptMemory(ERKStepCreate(&Impl::RightHandSide, 0.0, impl.state(), impl.context()), "ERKStepCreate");
  impl.Check(ERKStepSetErrHandlerFn(impl.memory(), &Impl::ErrorHandler, impl.callback_data()),
             "ERKStepSetErrHandlerFn");
  impl.Check(ERKStepSetUserData(impl.memory(), impl.callback_data()), "ERKStepSetUserData");
  impl.Check(ERKStepSetTableNum(impl.memory(), ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
  impl.Check(ERKStepSStolerances(impl.memory(), settings.relative_tolerance, settings.absolute_tolerance),
             "ERKStepSStolerances");
  impl.Check(ERKStepSetMaxNumSteps(impl.memory(), settings.max_steps_per_interval), "ERKStepSetMaxNumSteps");
  impl.WarmUp();
}

ArkodeExplicitIntegrator::~ArkodeExplicitIntegrator() = default;

void ArkodeExplicitIntegrator::Reset(double t0_sec, const double* x0) {
  impl_->Restart(t0_sec, x0);
  impl_->restarted = true;
}

void ArkodeExplicitIntegrator::IntegrateTo(double t_final_sec, double* x) {
  Impl& impl = *impl_;
  impl.BeginInterval(t_final_sec);
  if (impl.restarted) {
    const double interval_sec = t_final_sec - impl.time_sec();
    const double hint_sec = impl.step_hint_sec > 0.0 ? std::min(impl.step_hint_sec, interval_sec) : 0.0;
    impl.Check(ERKStepSetInitStep(impl.memory(), hint_sec), "ERKStepSetInitStep");
  }
  impl.EvolveTo(t_final_sec, x);
  impl.restarted = false;
  sunrealtype next_step_sec = 0.0;
  if (ERKStepGetCurrentStep(impl.memory(), &next_step_sec) == ARK_SUCCESS && next_step_sec > 0.0) {
    impl.step_hint_sec = next_step_sec;
  }
}

int ArkodeExplicitIntegrator::size() const { return impl_->size(); }

IntegratorStatistics ArkodeExplicitIntegrator::statistics() const { return impl_->Statistics(); }

}  // namespace idlearn
