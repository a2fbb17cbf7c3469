#include "diagrams/kuka/kuka_scenario.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "diagrams/kuka/kuka_config_schema.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

KukaConfig ShortRun(ControllerVariant variant, double learning_rate = 0.05) {
  KukaConfig c;
  c.duration_sec = 1.0;
  c.variant = variant;
  c.learning_rate = learning_rate;
  return c;
}

TEST(KukaScenarioTest, ARunTracksWithFiniteMetricsAndCountsItsEvents) {
  const KukaRunResult result = KukaScenario(ShortRun(ControllerVariant::kConst)).Run();
  EXPECT_EQ(result.ticks, 1000);  // 1 s at 1 kHz
  EXPECT_TRUE(std::isfinite(result.tracking_error_acceleration));
  EXPECT_GT(result.tracking_error_acceleration, 0.0);
  // The torque bias and friction are unknown to the model: the offset has work to do.
  EXPECT_GT(result.mean_abs_offset, 0.05);
  EXPECT_EQ(result.mean_abs_gp_feedforward, 0.0);
  EXPECT_EQ(result.joint_limit_violations, 0);
  EXPECT_EQ(result.rejected_samples, 0);
  EXPECT_GT(result.real_time_factor, 0.0);
  // The measured acceleration carries the noise: its error is the larger one.
  EXPECT_GT(result.tracking_error_acceleration_measured, result.tracking_error_acceleration);
}

TEST(KukaScenarioTest, TheSameSeedGivesTheSameRunAndAnotherSeedAnother) {
  KukaConfig config = ShortRun(ControllerVariant::kConst);
  config.duration_sec = 0.3;
  const KukaRunResult a = KukaScenario(config).Run();
  const KukaRunResult b = KukaScenario(config).Run();
  EXPECT_EQ(a.tracking_error_acceleration, b.tracking_error_acceleration);
  EXPECT_EQ(a.mean_abs_offset, b.mean_abs_offset);
  config.seed = 2;
  EXPECT_NE(KukaScenario(config).Run().mean_abs_offset, a.mean_abs_offset);
}

TEST(KukaScenarioTest, WithoutFeedbackTheArmDriftsFromItsCommand) {
  // NONE: tau = tau_rbd only; the bias and friction make the acceleration error larger than with CONST.
  KukaConfig none = ShortRun(ControllerVariant::kNone);
  KukaConfig constant = ShortRun(ControllerVariant::kConst, 0.2);
  EXPECT_GT(KukaScenario(none).Run().tracking_error_acceleration,
            KukaScenario(constant).Run().tracking_error_acceleration);
}

TEST(KukaScenarioTest, EveryKeyOfTheSchemaIsDescribedAndInvalidRunsAreRejected) {
  const std::string help = KukaConfigSchema().Describe(KukaConfig());
  for (const char* key : {"policy", "noise.torque_bias_nm", "noise.acceleration_relative_std", "plant.payload.com_m",
                          "plant.payload.attach_time_sec", "offset.step", "gp.window_size"}) {
    EXPECT_NE(help.find(key), std::string::npos) << key;
  }
  // Disturbances are bounded: an overflowing typo is a configuration error.
  KukaConfig config;
  EXPECT_THROWS_MESSAGE(KukaConfigSchema().Find("noise.torque_bias_nm")->set(config, "1e300", "key"), ConfigError,
                        "[0, 200]");
  EXPECT_THROWS_MESSAGE(KukaConfigSchema().Find("plant.friction.scale")->set(config, ".nan", "key"), ConfigError,
                        "[0, 100]");
  KukaConfig bad;
  bad.policy = 7;
  EXPECT_THROWS_MESSAGE(KukaScenario{bad}, std::invalid_argument, "policy must be 1, 2, 3 or 4", "got 7");
}

}  // namespace
}  // namespace idlearn
