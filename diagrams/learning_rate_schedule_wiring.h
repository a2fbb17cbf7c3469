#pragma once
/// @file
/// Adds a scenario's falling learning rate: the LearningRateSchedule block feeding the offset adapter's eta.

#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/port.h"
#include "blocks/gaussian_process_error_model.h"
#include "blocks/learning_rate_schedule.h"
#include "blocks/offset_adapter.h"

namespace idlearn {

/// Adds the block "learning_rate_schedule" of `num_joints` joints with `params` at `period_sec`, reading the
/// desired acceleration `qdd_desired` and the (previous tick's) measured one `qdd_actual`, and, if `gp` is
/// not null, the GP's output "predictive_variance_ratio"; connects its output "learning_rate" to `offset`'s
/// input of that name (the adapter must have been built with it). Add it after the scenario's other blocks
/// so that no block's noise stream changes. Returns the block.
LearningRateSchedule& AddLearningRateSchedule(DiagramBuilder& builder, int num_joints,
                                              const LearningRateSchedule::Params& params, double period_sec,
                                              OutputPort qdd_desired, OutputPort qdd_actual,
                                              const GaussianProcessErrorModel* gp, const OffsetAdapter& offset);

}  // namespace idlearn
