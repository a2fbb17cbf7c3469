#include "blocks/tracking_policy.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "blocks/constant_source.h"
#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"

namespace idlearn {
namespace {

struct Signals {
  Eigen::VectorXd q_ref, qdot_ref, qdd_ref, q, qdot;
};

Eigen::VectorXd DesiredAcceleration(double kp, double kd, const Signals& s) {
  DiagramBuilder builder;
  auto& policy = builder.Add<TrackingPolicy>("policy", static_cast<int>(s.q.size()), kp, kd);
  const std::vector<std::pair<const char*, const Eigen::VectorXd*>> inputs = {
      {"q_ref", &s.q_ref}, {"qdot_ref", &s.qdot_ref}, {"qdd_ref", &s.qdd_ref}, {"q", &s.q}, {"qdot", &s.qdot}};
  for (const auto& [name, value] : inputs) {
    auto& source = builder.Add<ConstantSource>(std::string("source_") + name, *value);
    builder.Connect(source.output("value"), policy.input(name));
  }
  const Diagram diagram = builder.Build();
  auto context = diagram.CreateContext();
  diagram.EvaluateOutputs(*context);
  return context->output(policy.output("qdd_desired"));
}

const Signals kSignals{Eigen::Vector2d(0.4, -0.1), Eigen::Vector2d(1.0, 0.5), Eigen::Vector2d(-2.0, 3.0),
                       Eigen::Vector2d(0.35, 0.05), Eigen::Vector2d(1.25, 0.25)};

TEST(TrackingPolicyTest, PdLawOnTheTrackingError) {
  const double kp = 100.0, kd = 20.0;
  const Eigen::VectorXd qdd = DesiredAcceleration(kp, kd, kSignals);
  const Eigen::Vector2d expected(-2.0 + kp * (0.4 - 0.35) + kd * (1.0 - 1.25),
                                 3.0 + kp * (-0.1 - 0.05) + kd * (0.5 - 0.25));
  EXPECT_LT((qdd - expected).cwiseAbs().maxCoeff(), 1e-12) << qdd.transpose();
}

TEST(TrackingPolicyTest, ZeroGainsFeedTheReferenceAccelerationForward) {
  EXPECT_EQ(DesiredAcceleration(0.0, 0.0, kSignals), kSignals.qdd_ref);
}

TEST(TrackingPolicyTest, OnTheReferenceTheFeedbackVanishes) {
  Signals on = kSignals;
  on.q = on.q_ref;
  on.qdot = on.qdot_ref;
  EXPECT_EQ(DesiredAcceleration(50.0, 7.0, on), on.qdd_ref);
}

TEST(TrackingPolicyTest, EachGainActsOnItsOwnError) {
  const Eigen::VectorXd position_only = DesiredAcceleration(10.0, 0.0, kSignals);
  const Eigen::VectorXd velocity_only = DesiredAcceleration(0.0, 10.0, kSignals);
  EXPECT_LT((position_only - (kSignals.qdd_ref + 10.0 * (kSignals.q_ref - kSignals.q))).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((velocity_only - (kSignals.qdd_ref + 10.0 * (kSignals.qdot_ref - kSignals.qdot))).cwiseAbs().maxCoeff(),
            1e-12);
}

TEST(TrackingPolicyTest, PortsAndFeedthrough) {
  const TrackingPolicy policy(3, 1.0, 1.0);
  ASSERT_EQ(policy.num_inputs(), 5);
  const std::vector<std::string> names = {"q_ref", "qdot_ref", "qdd_ref", "q", "qdot"};
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(policy.input_name(i), names[i]);
    EXPECT_EQ(policy.input_size(i), 3);
  }
  EXPECT_EQ(policy.output_name(0), "qdd_desired");
  EXPECT_EQ(policy.output_dependencies(0), (std::vector<int>{0, 1, 2, 3, 4}));
}

TEST(TrackingPolicyTest, RejectsNegativeOrNonFiniteGains) {
  EXPECT_THROW(TrackingPolicy(2, -1.0, 0.0), std::invalid_argument);
  EXPECT_THROW(TrackingPolicy(2, 0.0, -0.5), std::invalid_argument);
  EXPECT_THROW(TrackingPolicy(2, std::nan(""), 0.0), std::invalid_argument);
  EXPECT_THROW(TrackingPolicy(2, 0.0, std::numeric_limits<double>::infinity()), std::invalid_argument);
}

}  // namespace
}  // namespace idlearn
