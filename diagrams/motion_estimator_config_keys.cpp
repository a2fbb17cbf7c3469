#include "diagrams/motion_estimator_config_keys.h"

#include <stdexcept>

#include "blocks/framework/diagram_builder.h"
#include "diagrams/config_values.h"

namespace idlearn {

void CheckMotionEstimatorBuilds(const MotionEstimatorChoice& choice, double period_sec, const std::string& source) {
  if (choice.kind == MotionEstimatorChoice::Kind::kFiniteDifference) return;
  try {
    DiagramBuilder builder;
    AddMotionEstimator(builder, 1, period_sec, choice);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(source + ": keys 'estimator.*' (estimator.kind " + MotionEstimatorChoice::KindName(choice.kind) +
                      ") at control_period_sec " + FormatConfigReal(period_sec) + ": " + e.what());
  }
}

}  // namespace idlearn
