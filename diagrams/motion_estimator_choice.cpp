#include "diagrams/motion_estimator_choice.h"

#include <stdexcept>

#include "blocks/finite_difference_estimator.h"
#include "blocks/kalman_acceleration_estimator.h"
#include "blocks/savitzky_golay_estimator.h"

namespace idlearn {

const char* MotionEstimatorChoice::kAllowedKinds = "finite_difference, savitzky_golay, kalman";

std::string MotionEstimatorChoice::KindName(Kind kind) {
  switch (kind) {
    case Kind::kFiniteDifference:
      return "finite_difference";
    case Kind::kSavitzkyGolay:
      return "savitzky_golay";
    case Kind::kKalman:
      return "kalman";
  }
  throw std::invalid_argument("MotionEstimatorChoice: invalid kind " + std::to_string(static_cast<int>(kind)));
}

MotionEstimatorChoice::Kind MotionEstimatorChoice::ParseKind(const std::string& name) {
  for (Kind kind : {Kind::kFiniteDifference, Kind::kSavitzkyGolay, Kind::kKalman}) {
    if (name == KindName(kind)) return kind;
  }
  throw std::invalid_argument("MotionEstimatorChoice: unknown estimator \"" + name + "\"; allowed values are " +
                              kAllowedKinds);
}

MotionEstimator& AddMotionEstimator(DiagramBuilder& builder, int num_joints, double period_sec,
                                    const MotionEstimatorChoice& choice) {
  const std::string name = MotionEstimatorChoice::KindName(choice.kind);
  switch (choice.kind) {
    case MotionEstimatorChoice::Kind::kFiniteDifference:
      return builder.Add<FiniteDifferenceEstimator>(name, num_joints, period_sec);
    case MotionEstimatorChoice::Kind::kSavitzkyGolay:
      return builder.Add<SavitzkyGolayEstimator>(name, num_joints, period_sec, choice.window_size,
                                                 choice.polynomial_order);
    case MotionEstimatorChoice::Kind::kKalman:
      return builder.Add<KalmanAccelerationEstimator>(name, num_joints, period_sec, choice.measurement_std,
                                                      choice.jerk_psd);
  }
  throw std::invalid_argument("AddMotionEstimator: invalid kind " + std::to_string(static_cast<int>(choice.kind)));
}

}  // namespace idlearn
