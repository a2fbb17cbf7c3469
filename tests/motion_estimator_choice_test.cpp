// The estimator.* choice: each kind builds its block, and in the planar scenario the Savitzky-Golay
// filter of 3 samples and order 2 reproduces the paper's finite differences, while at 1 kHz with noisy
// positions the smoothing estimators cut CONST's tracking error several times over.

#include "diagrams/motion_estimator_choice.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "blocks/finite_difference_estimator.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/kalman_acceleration_estimator.h"
#include "blocks/savitzky_golay_estimator.h"
#include "diagrams/planar/planar_config.h"
#include "diagrams/planar/planar_scenario.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

using Kind = MotionEstimatorChoice::Kind;

TEST(MotionEstimatorChoiceTest, NamesReadBackAndUnknownNamesListTheAllowedOnes) {
  for (Kind kind : {Kind::kFiniteDifference, Kind::kSavitzkyGolay, Kind::kKalman}) {
    EXPECT_EQ(MotionEstimatorChoice::ParseKind(MotionEstimatorChoice::KindName(kind)), kind);
  }
  EXPECT_THROWS_MESSAGE(MotionEstimatorChoice::ParseKind("sg"), std::invalid_argument, "\"sg\"",
                        "finite_difference, savitzky_golay, kalman");
  EXPECT_EQ(MotionEstimatorChoice().kind, Kind::kFiniteDifference) << "the paper's estimator by default";
}

TEST(MotionEstimatorChoiceTest, EachKindBuildsItsBlockWithTheChosenParameters) {
  DiagramBuilder builder;
  MotionEstimatorChoice choice;
  MotionEstimator& fd = AddMotionEstimator(builder, 2, 0.01, choice);
  EXPECT_NE(dynamic_cast<FiniteDifferenceEstimator*>(&fd), nullptr);
  EXPECT_EQ(fd.name(), "finite_difference");
  choice.kind = Kind::kSavitzkyGolay;
  choice.window_size = 9;
  choice.polynomial_order = 3;
  auto* sg = dynamic_cast<SavitzkyGolayEstimator*>(&AddMotionEstimator(builder, 2, 0.01, choice));
  ASSERT_NE(sg, nullptr);
  EXPECT_EQ(sg->name(), "savitzky_golay");
  EXPECT_EQ(sg->acceleration_weights().size(), 9);
  choice.kind = Kind::kKalman;
  choice.measurement_std = 1e-3;
  auto* kalman = dynamic_cast<KalmanAccelerationEstimator*>(&AddMotionEstimator(builder, 2, 0.01, choice));
  ASSERT_NE(kalman, nullptr);
  EXPECT_EQ(kalman->name(), "kalman");
  EXPECT_EQ(kalman->num_joints(), 2);
  choice.polynomial_order = 9;
  choice.kind = Kind::kSavitzkyGolay;
  EXPECT_THROWS_MESSAGE(AddMotionEstimator(builder, 2, 0.01, choice), std::invalid_argument, "polynomial_order");
}

PlanarConfig ConstAt(double period_sec, double noise_std) {
  PlanarConfig config;
  config.variant = ControllerVariant::kConst;
  config.control_period_sec = period_sec;
  config.noise_std = noise_std;
  config.learning_rate = 0.5;
  return config;
}

TEST(MotionEstimatorChoiceTest, SavitzkyGolayOfThreeSamplesAndOrderTwoReproducesTheFiniteDifferences) {
  for (ControllerVariant variant : {ControllerVariant::kConst, ControllerVariant::kGpConst}) {
    PlanarConfig config = ConstAt(0.01, 1e-4);
    config.variant = variant;
    const PlanarRunResult fd = PlanarScenario(config).Run();
    config.estimator.kind = Kind::kSavitzkyGolay;
    config.estimator.window_size = 3;
    config.estimator.polynomial_order = 2;
    const PlanarRunResult sg = PlanarScenario(config).Run();
    ASSERT_TRUE(fd.status.ok() && sg.status.ok());
    // The same filter with weights from a QR: rounding differences only, which the closed loop (and the
    // GP's hyperparameter steps) carry on to about 3e-9 of the error.
    EXPECT_NEAR(sg.tracking_error_position, fd.tracking_error_position, 1e-7 * fd.tracking_error_position)
        << VariantName(variant);
    EXPECT_NEAR(sg.mean_abs_offset, fd.mean_abs_offset, 1e-7 * fd.mean_abs_offset) << VariantName(variant);
  }
}

TEST(MotionEstimatorChoiceTest, AtOneKilohertzTheSmoothingEstimatorsCutTheConstError) {
  // Double differences at 1 ms turn 1e-4 m of noise into about 245 m/s^2 of acceleration noise, which the
  // offset adapter feeds back as torque.
  const PlanarConfig paper = ConstAt(0.001, 1e-4);
  const PlanarRunResult fd = PlanarScenario(paper).Run();
  PlanarConfig smoothed = paper;
  smoothed.estimator.kind = Kind::kSavitzkyGolay;
  smoothed.estimator.window_size = 15;
  const PlanarRunResult sg = PlanarScenario(smoothed).Run();
  smoothed.estimator.kind = Kind::kKalman;
  smoothed.estimator.measurement_std = 1e-4;
  const PlanarRunResult kalman = PlanarScenario(smoothed).Run();
  ASSERT_TRUE(fd.status.ok() && sg.status.ok() && kalman.status.ok());
  EXPECT_LT(sg.tracking_error_position, fd.tracking_error_position / 3.0);
  EXPECT_LT(kalman.tracking_error_position, fd.tracking_error_position / 3.0);
  std::printf("CONST at 1 kHz, noise 1e-4 m: finite differences %.6g m, Savitzky-Golay (15, 2) %.6g m, Kalman %.6g m\n",
              fd.tracking_error_position, sg.tracking_error_position, kalman.tracking_error_position);
}

}  // namespace
}  // namespace idlearn
