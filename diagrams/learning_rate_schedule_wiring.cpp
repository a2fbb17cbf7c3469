#include "diagrams/learning_rate_schedule_wiring.h"

namespace idlearn {

LearningRateSchedule& AddLearningRateSchedule(DiagramBuilder& builder, int num_joints,
                                              const LearningRateSchedule::Params& params, double period_sec,
                                              OutputPort qdd_desired, OutputPort qdd_actual,
                                              const GaussianProcessErrorModel* gp, const OffsetAdapter& offset) {
  auto& schedule =
      builder.Add<LearningRateSchedule>("learning_rate_schedule", num_joints, params, period_sec, gp != nullptr);
  builder.Connect(qdd_desired, schedule.input("qdd_desired"));
  builder.Connect(qdd_actual, schedule.input("qdd_actual"));
  if (gp != nullptr)
    builder.Connect(gp->output("predictive_variance_ratio"), schedule.input("predictive_variance_ratio"));
  builder.Connect(schedule.output("learning_rate"), offset.input("learning_rate"));
  return schedule;
}

}  // namespace idlearn
