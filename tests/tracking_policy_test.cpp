#include "blocks/tracking_policy.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "blocks/constant_source.h"
#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "blocks/sinusoidal_trajectory.h"
#include "tests/discrete_double_integrator.h"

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

/// Tracking error q_ref - q of joint 0 per tick when the policy drives the exact double integrator
/// q'' = qdd_desired along the figure eight from q = q_ref(0) at rest: an initial velocity error
/// qdot_ref(0) - 0 = 0.4 * 2 pi * 0.2 m/s.
std::vector<double> FigureEightTrackingError(double kp, double kd, double period_sec, double duration_sec) {
  DiagramBuilder builder;
  auto& reference = builder.Add<SinusoidalTrajectory>("reference", SinusoidalTrajectory::PlanarFigureEight());
  auto& plant = builder.Add<testing::DiscreteDoubleIntegrator>("plant", Eigen::Vector2d::Zero(), period_sec);
  auto& policy = builder.Add<TrackingPolicy>("policy", 2, kp, kd);
  for (const char* name : {"q_ref", "qdot_ref", "qdd_ref"}) builder.Connect(reference.output(name), policy.input(name));
  builder.Connect(plant.output("q"), policy.input("q"));
  builder.Connect(plant.output("qdot"), policy.input("qdot"));
  builder.Connect(policy.output("qdd_desired"), plant.input("qdd"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  std::vector<double> error;
  simulator.AddMonitor([&](const Context& c) {
    error.push_back(c.output(reference.output("q_ref"))[0] - c.output(plant.output("q"))[0]);
  });
  simulator.Initialize();
  const auto ticks = static_cast<std::int64_t>(std::llround(duration_sec / period_sec));
  for (std::int64_t k = 0; k < ticks; ++k) simulator.Step();
  return error;
}

TEST(TrackingPolicyTest, WithoutGainsAVelocityErrorDriftsForeverWithCriticalGainsItDecays) {
  constexpr double kPi = 3.14159265358979323846;
  constexpr double kDt = 1e-3;
  const double v0 = 0.4 * 2.0 * kPi * 0.2;  // initial velocity error [m/s]
  // kp = kd = 0: nothing acts on the velocity error, so the position error grows as v0 t without bound.
  const std::vector<double> open = FigureEightTrackingError(0.0, 0.0, kDt, 20.0);
  ASSERT_EQ(open.size(), 20001u);
  for (std::size_t k = 0; k < open.size(); k += 1000) {
    EXPECT_NEAR(open[k], v0 * static_cast<double>(k) * kDt, 2e-3) << "t = " << static_cast<double>(k) * kDt;
  }
  // kp = w^2, kd = 2 w (critically damped): e'' + 2 w e' + w^2 e = 0 with e(0) = 0, e'(0) = v0 gives
  // e(t) = v0 t exp(-w t), peaking at v0 / (w e) at t = 1 / w and then decaying for good.
  const double w = 2.0;
  const std::vector<double> closed = FigureEightTrackingError(w * w, 2.0 * w, kDt, 20.0);
  ASSERT_EQ(closed.size(), 20001u);
  const double peak = v0 / (w * std::exp(1.0));
  for (std::size_t k = 0; k < closed.size(); ++k) {
    const double t = static_cast<double>(k) * kDt;
    ASSERT_NEAR(closed[k], v0 * t * std::exp(-w * t), 0.01 * peak) << "t = " << t;
  }
  EXPECT_LT(std::abs(closed.back()), 1e-3 * peak);
}

}  // namespace
}  // namespace idlearn
