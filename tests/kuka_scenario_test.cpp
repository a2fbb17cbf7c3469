#include "diagrams/kuka/kuka_scenario.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>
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

TEST(KukaScenarioTest, PerJointMetricsAverageToTheTotalsAndTheCsvLogHasEveryTick) {
  KukaConfig config = ShortRun(ControllerVariant::kGpConst);
  config.duration_sec = 0.2;
  config.log_csv = true;
  std::ostringstream stream;
  const KukaRunResult r = KukaScenario(config).Run(&stream);
  const std::string csv_log = stream.str();
  ASSERT_EQ(r.tracking_error_acceleration_per_joint.size(), 7);
  ASSERT_EQ(r.mean_abs_offset_per_joint.size(), 7);
  ASSERT_EQ(r.mean_abs_gp_feedforward_per_joint.size(), 7);
  // Every joint has as many ticks: the total mean is the mean of the joints' means.
  EXPECT_NEAR(r.tracking_error_acceleration_per_joint.mean(), r.tracking_error_acceleration, 1e-12);
  EXPECT_NEAR(r.mean_abs_offset_per_joint.mean(), r.mean_abs_offset, 1e-12);
  EXPECT_NEAR(r.mean_abs_gp_feedforward_per_joint.mean(), r.mean_abs_gp_feedforward, 1e-12);
  // Header + rows 0..200 (each tick and the state after the last).
  const std::string header = csv_log.substr(0, csv_log.find('\n'));
  for (const char* column :
       {"time_sec", "q[6]", "qdot[0]", "goal[3]", "qdd_desired[6]", "qdd_true[0]", "w[6]", "psi[6]"}) {
    EXPECT_NE(header.find(column), std::string::npos) << column << " in " << header;
  }
  EXPECT_EQ(std::count(csv_log.begin(), csv_log.end(), '\n'), 1 + 201);
  // Without a GP no per-joint Psi.
  config.variant = ControllerVariant::kConst;
  const KukaRunResult quiet = KukaScenario(config).Run();
  EXPECT_EQ(quiet.mean_abs_gp_feedforward_per_joint.size(), 0);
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

TEST(KukaScenarioTest, DecilesPartitionTheRunAndARunOfFewerTicksLeavesTenthsEmpty) {
  KukaConfig config = ShortRun(ControllerVariant::kConst);
  config.duration_sec = 0.05;  // 50 ticks: tenths of 5
  const KukaRunResult r = KukaScenario(config).Run();
  ASSERT_TRUE(r.status.ok()) << r.status.reason;
  double mean = 0.0;
  for (const double decile : r.tracking_error_position_by_decile) {
    ASSERT_TRUE(std::isfinite(decile));
    mean += decile / 10.0;  // equal tenths: the mean of the deciles is the run's mean
  }
  EXPECT_NEAR(mean, r.tracking_error_position, 1e-12 * r.tracking_error_position);
  config.duration_sec = 0.005;  // 5 ticks: half of the tenths hold no tick
  const KukaRunResult short_run = KukaScenario(config).Run();
  int empty = 0;
  for (const double decile : short_run.tracking_error_position_by_decile) empty += std::isnan(decile) ? 1 : 0;
  EXPECT_EQ(empty, 5);
}

}  // namespace
}  // namespace idlearn
