// The provided scenario kuka_robust: the grid of kuka_tables (policies I-IV x learning rates 0.2, 0.05, 0.01 x
// CONST / GP+CONST x seeds 1-3) on the same arm and disturbances, with the GP's noise floor raised from
// 0.05 N m to 0.1 N m on joints 1-5 and nothing else changed; and one short run of it that finishes.

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "diagrams/cli/embedded_scenarios.h"
#include "diagrams/cli/kuka_command.h"
#include "diagrams/cli/scenario_document.h"
#include "diagrams/kuka/kuka_config_schema.h"
#include "diagrams/kuka/kuka_scenario.h"

namespace idlearn {
namespace {

/// The runs of the embedded scenario `name` with `overrides`.
std::vector<KukaConfig> EmbeddedRuns(const std::string& name, const std::vector<std::string>& overrides = {}) {
  const EmbeddedScenario* scenario = FindEmbeddedScenario(name);
  EXPECT_NE(scenario, nullptr) << name;
  const std::string source = name + ".yaml";
  return ExpandSweep(KukaConfigSchema(),
                     LoadKukaScenarioFile(ReadScenarioDocument(scenario->yaml, source, overrides), source));
}

TEST(KukaRobustTest, IsTheGridOfKukaTablesWithOnlyTheGpNoiseFloorOfJointsOneToFiveRaised) {
  const std::vector<KukaConfig> robust = EmbeddedRuns("kuka_robust");
  const std::vector<KukaConfig> paper = EmbeddedRuns("kuka_tables");
  ASSERT_EQ(robust.size(), 72u);
  ASSERT_EQ(robust.size(), paper.size());
  for (std::size_t i = 0; i < robust.size(); ++i) {
    const KukaConfig& r = robust[i];
    const KukaConfig& p = paper[i];
    SCOPED_TRACE("run " + std::to_string(i));
    EXPECT_EQ(r.policy, p.policy);
    EXPECT_EQ(r.learning_rate, p.learning_rate);
    EXPECT_EQ(r.variant, p.variant);
    EXPECT_EQ(r.seed, p.seed);
    EXPECT_EQ(r.duration_sec, p.duration_sec);
    EXPECT_EQ(r.control_period_sec, p.control_period_sec);
    EXPECT_EQ(r.model_urdf, p.model_urdf);
    EXPECT_EQ(r.offset_step, p.offset_step);
    EXPECT_EQ(r.disturbances.torque_bias_nm, p.disturbances.torque_bias_nm);
    EXPECT_EQ(r.disturbances.torque_noise_std_nm, p.disturbances.torque_noise_std_nm);
    EXPECT_EQ(r.disturbances.acceleration_noise_std, p.disturbances.acceleration_noise_std);
    EXPECT_EQ(r.disturbances.acceleration_noise_relative_std, p.disturbances.acceleration_noise_relative_std);
    EXPECT_EQ(r.disturbances.friction_enabled, p.disturbances.friction_enabled);
    EXPECT_EQ(r.gp.window_size, p.gp.window_size);
    EXPECT_EQ(r.gp.prediction_smoothing, p.gp.prediction_smoothing);
    EXPECT_EQ(r.gp.hyperparameters.smoothing, p.gp.hyperparameters.smoothing);
    EXPECT_EQ(r.gp.input_weights.q, p.gp.input_weights.q);
    EXPECT_EQ(r.gp.input_weights.qdd, p.gp.input_weights.qdd);
    EXPECT_EQ(r.gp.target, p.gp.target);
    EXPECT_EQ(r.estimator.kind, p.estimator.kind);
    EXPECT_EQ(r.learning_rate_schedule.enabled, p.learning_rate_schedule.enabled);
    EXPECT_EQ(r.gp.hyperparameters.lower.noise_std, 0.05);
    EXPECT_EQ(p.gp.hyperparameters.lower.noise_std, 0.05);
    Eigen::VectorXd floors(7);
    floors << 0.1, 0.1, 0.1, 0.1, 0.1, 0.0, 0.0;
    EXPECT_EQ(r.gp.noise_floor_per_joint, floors);
    EXPECT_TRUE(p.gp.noise_floor_per_joint.isZero());
  }
}

TEST(KukaRobustTest, AShortRunOfItsEtaOneHundredthCellFinishes) {
  const std::vector<KukaConfig> runs =
      EmbeddedRuns("kuka_robust", {"duration_sec=0.3", "sweep.policy=[1]", "sweep.learning_rate=[0.01]",
                                   "sweep.variant=[GP+CONST]", "sweep.seed=[1]"});
  ASSERT_EQ(runs.size(), 1u);
  const KukaRunResult result = KukaScenario(runs[0]).Run();
  ASSERT_TRUE(result.status.ok());
  EXPECT_GT(result.tracking_error_acceleration, 0.0);
  EXPECT_EQ(result.joint_limit_violations, 0);
}

}  // namespace
}  // namespace idlearn
