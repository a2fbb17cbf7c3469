#pragma once
/// @file
/// Which velocity and acceleration estimator a scenario's controller uses (keys estimator.*), and
/// building it.

#include <string>

#include "blocks/framework/diagram_builder.h"
#include "blocks/motion_estimator.h"

namespace idlearn {

/// The estimator of the controller's qdot and qdd_actual (docs/estimators.md). The default is the
/// paper's: backward finite differences.
struct MotionEstimatorChoice {
  enum class Kind { kFiniteDifference, kSavitzkyGolay, kKalman };
  Kind kind = Kind::kFiniteDifference;
  int window_size = 15;           ///< Savitzky-Golay: samples m in [3, 200]
  int polynomial_order = 2;       ///< Savitzky-Golay: order p in [2, m - 1]
  double measurement_std = 1e-4;  ///< Kalman: position noise std [m or rad], > 0
  double jerk_psd = 1e2;          ///< Kalman: white-jerk spectral density [units^2/s^5], > 0

  /// "finite_difference", "savitzky_golay" or "kalman".
  static std::string KindName(Kind kind);
  /// The kind named `name`; throws std::invalid_argument for any other name.
  static Kind ParseKind(const std::string& name);
  /// The names KindName() gives, comma-separated.
  static const char* kAllowedKinds;
};

/// Adds the chosen estimator of `num_joints` joints at `period_sec` to `builder`, named after its kind
/// ("finite_difference", "savitzky_golay" or "kalman"), and returns it. Throws std::invalid_argument as
/// the estimator's constructor does.
MotionEstimator& AddMotionEstimator(DiagramBuilder& builder, int num_joints, double period_sec,
                                    const MotionEstimatorChoice& choice);

}  // namespace idlearn
