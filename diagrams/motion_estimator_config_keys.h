#pragma once
/// @file
/// The configuration keys of the controller's velocity and acceleration estimator ("estimator.kind",
/// ...), for every scenario kind that estimates them from measured positions.

#include <cstdint>
#include <functional>
#include <string>

#include "blocks/savitzky_golay_estimator.h"
#include "diagrams/config_error.h"
#include "diagrams/config_schema.h"
#include "diagrams/motion_estimator_choice.h"

namespace idlearn {

/// Builds `choice`'s estimator at `period_sec` [s] once; throws ConfigError naming `source`, the estimator.*
/// keys and the estimator's own message if it cannot be built.
void CheckMotionEstimatorBuilds(const MotionEstimatorChoice& choice, double period_sec, const std::string& source);

/// Declares the estimator.* keys of `schema` on the choice `estimator` returns, and the checks at load that
/// the Savitzky-Golay order is below its window and that the chosen estimator can be built at the control
/// period `period_sec` returns (e.g. a Kalman filter whose noise ratio has no finite Riccati solution).
/// estimator.kind is finite_difference by default (the paper's).
template <class Config>
void AddMotionEstimatorKeys(ConfigSchema<Config>& schema, std::function<MotionEstimatorChoice&(Config&)> estimator,
                            std::function<double(const Config&)> period_sec) {
  schema
      .Choice(
          "estimator.kind", MotionEstimatorChoice::kAllowedKinds,
          "how qdot and qdd_actual are estimated from the measured positions (docs/estimators.md)",
          [estimator](Config& c, const std::string& v) { estimator(c).kind = MotionEstimatorChoice::ParseKind(v); },
          [estimator](const Config& c) {
            Config copy = c;
            return MotionEstimatorChoice::KindName(estimator(copy).kind);
          })
      .Integer(
          "estimator.window_size", SavitzkyGolayEstimator::kMinWindowSize, SavitzkyGolayEstimator::kMaxWindowSize,
          "savitzky_golay: samples m of the least-squares polynomial (the current one included)",
          [estimator](Config& c, std::int64_t v) { estimator(c).window_size = static_cast<int>(v); },
          [estimator](const Config& c) {
            Config copy = c;
            return estimator(copy).window_size;
          })
      .Integer(
          "estimator.polynomial_order", SavitzkyGolayEstimator::kMinPolynomialOrder,
          SavitzkyGolayEstimator::kMaxWindowSize - 1, "savitzky_golay: order p of the polynomial, below the window",
          [estimator](Config& c, std::int64_t v) { estimator(c).polynomial_order = static_cast<int>(v); },
          [estimator](const Config& c) {
            Config copy = c;
            return estimator(copy).polynomial_order;
          })
      .Real("estimator.measurement_std", ConfigRange::Positive(),
            "kalman: std of the position noise the filter assumes [m or rad]",
            [estimator](Config& c) -> double& { return estimator(c).measurement_std; })
      .Real("estimator.jerk_psd", ConfigRange::Positive(),
            "kalman: spectral density of the white jerk of the constant-acceleration model [m^2/s^5 or rad^2/s^5]",
            [estimator](Config& c) -> double& { return estimator(c).jerk_psd; })
      .CrossCheck([estimator, period_sec](const Config& c, const std::string& source) {
        Config copy = c;
        const MotionEstimatorChoice& choice = estimator(copy);
        if (choice.kind == MotionEstimatorChoice::Kind::kSavitzkyGolay &&
            choice.polynomial_order >= choice.window_size) {
          throw ConfigError(source + ": key 'estimator.polynomial_order' (" + std::to_string(choice.polynomial_order) +
                            ") must be below estimator.window_size (" + std::to_string(choice.window_size) + ")");
        }
        CheckMotionEstimatorBuilds(choice, period_sec(c), source);
      });
}

}  // namespace idlearn
