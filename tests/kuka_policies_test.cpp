#include "diagrams/kuka/kuka_policies.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "blocks/joint_limit_monitor.h"
#include "blocks/lqr_policy_sequencer.h"
#include "tests/discrete_double_integrator.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(KukaPoliciesTest, LimitsAreTheLwr4Datasheet) {
  const Eigen::VectorXd upper = KukaJointUpperLimitsRad();
  const Eigen::VectorXd velocity = KukaJointVelocityLimitsRadPerSec();
  const double degrees[7] = {170, 120, 170, 120, 170, 120, 170};
  const double degrees_per_sec[7] = {110, 110, 128, 128, 204, 184, 184};
  for (int j = 0; j < kKukaJoints; ++j) {
    EXPECT_NEAR(upper[j], degrees[j] * kPi / 180.0, 1e-12) << "joint " << j + 1;
    EXPECT_NEAR(velocity[j], degrees_per_sec[j] * kPi / 180.0, 1e-12) << "joint " << j + 1;
  }
}

TEST(KukaPoliciesTest, EveryGoalLiesInsideTheLimitsWithTheMargin) {
  const Eigen::VectorXd upper = KukaJointUpperLimitsRad();
  for (int policy = 1; policy <= 4; ++policy) {
    const std::vector<Eigen::VectorXd> goals = KukaPolicyGoals(policy);
    EXPECT_GE(goals.size(), 3u) << "policy " << policy;
    EXPECT_LE(goals.size(), 5u) << "policy " << policy;
    for (std::size_t i = 0; i < goals.size(); ++i) {
      ASSERT_EQ(goals[i].size(), kKukaJoints) << "policy " << policy << " goal " << i;
      for (int j = 0; j < kKukaJoints; ++j) {
        EXPECT_LE(std::abs(goals[i][j]), upper[j] - kKukaPolicyGoalMarginRad)
            << "policy " << policy << " goal " << i << " joint " << j + 1;
      }
    }
  }
  EXPECT_GE(kKukaPolicyGoalMarginRad, 0.8);
}

TEST(KukaPoliciesTest, TheFourSequencesDifferAndMoveInBoundedSteps) {
  std::vector<std::vector<Eigen::VectorXd>> policies;
  for (int policy = 1; policy <= 4; ++policy) policies.push_back(KukaPolicyGoals(policy));
  for (std::size_t a = 0; a < policies.size(); ++a) {
    for (std::size_t b = a + 1; b < policies.size(); ++b) {
      EXPECT_NE(policies[a], policies[b]) << "policies " << a + 1 << " and " << b + 1;
      // No goal is shared between two policies.
      for (const Eigen::VectorXd& goal_a : policies[a]) {
        for (const Eigen::VectorXd& goal_b : policies[b]) EXPECT_GT((goal_a - goal_b).cwiseAbs().maxCoeff(), 0.05);
      }
    }
  }
  // Which joints move differs between the policies: I only the pitch joints, II only the roll joints 1, 5, 7.
  const auto moved = [](const std::vector<Eigen::VectorXd>& goals) {
    Eigen::VectorXd range = Eigen::VectorXd::Zero(kKukaJoints);
    for (const Eigen::VectorXd& goal : goals) range = range.cwiseMax((goal - goals.front()).cwiseAbs());
    return range;
  };
  const Eigen::VectorXd moved_1 = moved(policies[0]), moved_2 = moved(policies[1]);
  for (int j : {0, 2, 4, 6}) EXPECT_EQ(moved_1[j], 0.0) << "policy I, joint " << j + 1;
  for (int j : {1, 2, 3, 5}) EXPECT_EQ(moved_2[j], 0.0) << "policy II, joint " << j + 1;
  double twist_min = 0.0, twist_max = 0.0;  // III twists the upper arm (joint 3) both ways
  for (const Eigen::VectorXd& goal : policies[2]) {
    twist_min = std::min(twist_min, goal[2]);
    twist_max = std::max(twist_max, goal[2]);
  }
  EXPECT_GT(twist_max, 1.0);
  EXPECT_LT(twist_min, -0.9);
  EXPECT_GT(moved(policies[3]).minCoeff(), 0.5);  // IV moves every joint
  const Eigen::VectorXd home = KukaHomePosture();
  for (std::size_t p = 0; p < policies.size(); ++p) {
    const std::vector<Eigen::VectorXd>& goals = policies[p];
    EXPECT_LE((goals.front() - home).cwiseAbs().maxCoeff(), 0.4 + 1e-12) << "policy " << p + 1;
    for (std::size_t i = 0; i < goals.size(); ++i) {
      const Eigen::VectorXd& next = goals[(i + 1) % goals.size()];  // the last one back to the first
      EXPECT_LE((next - goals[i]).cwiseAbs().maxCoeff(), 1.5) << "policy " << p + 1 << " goal " << i;
    }
  }
}

TEST(KukaPoliciesTest, SuggestedSettingsDriveADoubleIntegratorThroughEachPolicyWithinTheLimits) {
  const KukaPolicySettings settings;
  const Eigen::VectorXd upper = KukaJointUpperLimitsRad();
  const Eigen::VectorXd velocity_limit = KukaJointVelocityLimitsRadPerSec();
  for (int policy = 1; policy <= 4; ++policy) {
    DiagramBuilder builder;
    auto& plant = builder.Add<testing::DiscreteDoubleIntegrator>("plant", KukaHomePosture(), settings.period_sec);
    auto& sequencer = builder.Add<LqrPolicySequencer>("policy", KukaPolicySequencerParams(policy, settings));
    auto& limits = builder.Add<JointLimitMonitor>("limits", -upper, upper, settings.period_sec);
    builder.Connect(plant.output("q"), sequencer.input("q"));
    builder.Connect(plant.output("qdot"), sequencer.input("qdot"));
    builder.Connect(sequencer.output("qdd_desired"), plant.input("qdd"));
    builder.Connect(plant.output("q"), limits.input("q"));
    const Diagram diagram = builder.Build();
    Simulator simulator(diagram);
    Eigen::VectorXd peak_speed = Eigen::VectorXd::Zero(kKukaJoints);
    simulator.AddMonitor(
        [&](const Context& c) { peak_speed = peak_speed.cwiseMax(c.output(plant.output("qdot")).cwiseAbs()); });
    simulator.Initialize();
    const Context& context = simulator.context();
    while (sequencer.CompletedSequences(context) < 1 && context.time_sec() < 60.0) simulator.Step();
    EXPECT_EQ(sequencer.CompletedSequences(context), 1) << "policy " << policy;
    EXPECT_EQ(sequencer.Switches(context), sequencer.num_goals() - 1) << "policy " << policy;
    EXPECT_EQ(sequencer.Timeouts(context), 0) << "policy " << policy;
    EXPECT_EQ(limits.ViolationTicks(context), 0) << "policy " << policy;
    for (int j = 0; j < kKukaJoints; ++j) {
      EXPECT_LT(peak_speed[j], 1.3) << "policy " << policy << " joint " << j + 1;
      EXPECT_LT(peak_speed[j], velocity_limit[j]) << "policy " << policy << " joint " << j + 1;
    }
    for (int j = 0; j < kKukaJoints; ++j) EXPECT_NEAR(sequencer.Gain(j)(0), 4.0, 1e-9);
  }
}

TEST(KukaPoliciesTest, OtherPolicyNumbersAreRejected) {
  EXPECT_THROWS_MESSAGE(KukaPolicyGoals(0), std::invalid_argument, "KukaPolicyGoals", "1, 2, 3 or 4", "got 0");
  EXPECT_THROWS_MESSAGE(KukaPolicyGoals(5), std::invalid_argument, "1, 2, 3 or 4", "got 5");
  EXPECT_THROWS_MESSAGE(KukaPolicySequencerParams(-1), std::invalid_argument, "1, 2, 3 or 4", "got -1");
}

}  // namespace
}  // namespace idlearn
