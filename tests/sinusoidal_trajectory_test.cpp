#include "blocks/sinusoidal_trajectory.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <vector>

#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"

namespace idlearn {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A trajectory with several terms per joint, an unused joint and offsets.
SinusoidalTrajectory Mixed() {
  return SinusoidalTrajectory(Eigen::Vector3d(0.1, -0.2, 0.7),
                              {{0, 0.5, 0.3, 0.2}, {0, 0.1, 1.1, -1.0}, {1, 0.25, 0.7, 2.0}});
}

/// The block's outputs at time `t` (tick 0 of a fresh Context).
struct Sample {
  Eigen::VectorXd q, qdot, qdd;
};

class TrajectoryRig {
 public:
  explicit TrajectoryRig(const SinusoidalTrajectory& trajectory) {
    DiagramBuilder builder;
    block_ = &builder.Add<SinusoidalTrajectory>("reference", trajectory);
    diagram_ = std::make_unique<Diagram>(builder.Build());
    context_ = diagram_->CreateContext();
  }
  Sample At(double t) {
    context_->SetTick(0, t);
    diagram_->EvaluateOutputs(*context_);
    return {context_->output(block_->output("q_ref")), context_->output(block_->output("qdot_ref")),
            context_->output(block_->output("qdd_ref"))};
  }

 private:
  const SinusoidalTrajectory* block_ = nullptr;
  std::unique_ptr<Diagram> diagram_;
  std::unique_ptr<Context> context_;
};

TEST(SinusoidalTrajectoryTest, PositionMatchesTheClosedForm) {
  TrajectoryRig rig(Mixed());
  for (double t : {0.0, 0.37, 1.0, 2.5, 4.99}) {
    const Sample s = rig.At(t);
    EXPECT_NEAR(s.q[0], 0.1 + 0.5 * std::sin(2 * kPi * 0.3 * t + 0.2) + 0.1 * std::sin(2 * kPi * 1.1 * t - 1.0), 1e-14);
    EXPECT_NEAR(s.q[1], -0.2 + 0.25 * std::sin(2 * kPi * 0.7 * t + 2.0), 1e-14);
    EXPECT_EQ(s.q[2], 0.7);  // no term: constant offset, zero derivatives
    EXPECT_EQ(s.qdot[2], 0.0);
    EXPECT_EQ(s.qdd[2], 0.0);
  }
}

TEST(SinusoidalTrajectoryTest, DerivativesMatchCentralDifferencesOfThePosition) {
  TrajectoryRig rig(Mixed());
  for (double t : {0.0, 0.37, 1.0, 2.5, 4.99}) {
    const Sample s = rig.At(t);
    const double h1 = 1e-5;
    const Eigen::VectorXd velocity = (rig.At(t + h1).q - rig.At(t - h1).q) / (2.0 * h1);
    const double h2 = 1e-4;
    const Eigen::VectorXd acceleration = (rig.At(t + h2).q - 2.0 * rig.At(t).q + rig.At(t - h2).q) / (h2 * h2);
    EXPECT_LT((s.qdot - velocity).cwiseAbs().maxCoeff(), 1e-7) << "t = " << t;
    EXPECT_LT((s.qdd - acceleration).cwiseAbs().maxCoeff(), 1e-6) << "t = " << t;
    // And the acceleration is the central difference of the velocity.
    const Eigen::VectorXd from_velocity = (rig.At(t + h1).qdot - rig.At(t - h1).qdot) / (2.0 * h1);
    EXPECT_LT((s.qdd - from_velocity).cwiseAbs().maxCoeff(), 1e-7) << "t = " << t;
  }
}

TEST(SinusoidalTrajectoryTest, EvaluateAgreesWithTheOutputs) {
  const SinusoidalTrajectory trajectory = Mixed();
  TrajectoryRig rig(trajectory);
  Eigen::VectorXd q(3), qdot(3), qdd(3);
  for (double t : {0.0, 0.8, 3.3}) {
    trajectory.Evaluate(t, q, qdot, qdd);
    const Sample s = rig.At(t);
    EXPECT_EQ(q, s.q);
    EXPECT_EQ(qdot, s.qdot);
    EXPECT_EQ(qdd, s.qdd);
  }
}

TEST(SinusoidalTrajectoryTest, PlanarFigureEightIsThePapersTrajectory) {
  const SinusoidalTrajectory eight = SinusoidalTrajectory::PlanarFigureEight();
  ASSERT_EQ(eight.num_joints(), 2);
  Eigen::VectorXd q(2), qdot(2), qdd(2), q_later(2), unused(2);
  for (double t : {0.0, 0.6, 1.25, 3.1}) {
    eight.Evaluate(t, q, qdot, qdd);
    const double wx = 2 * kPi * 0.2, wy = 2 * kPi * 0.4;
    EXPECT_NEAR(q[0], 0.4 * std::sin(wx * t), 1e-14);
    EXPECT_NEAR(q[1], 0.2 * std::sin(wy * t), 1e-14);
    EXPECT_NEAR(qdot[0], 0.4 * wx * std::cos(wx * t), 1e-14);
    EXPECT_NEAR(qdot[1], 0.2 * wy * std::cos(wy * t), 1e-14);
    EXPECT_NEAR(qdd[0], -0.4 * wx * wx * std::sin(wx * t), 1e-14);
    EXPECT_NEAR(qdd[1], -0.2 * wy * wy * std::sin(wy * t), 1e-14);
    eight.Evaluate(t + 5.0, q_later, unused, unused);  // period 5 s
    EXPECT_NEAR((q_later - q).cwiseAbs().maxCoeff(), 0.0, 1e-12);
  }
}

TEST(SinusoidalTrajectoryTest, CopyBehavesLikeTheOriginal) {
  const SinusoidalTrajectory original = Mixed();
  const SinusoidalTrajectory copy(original);  // NOLINT(performance-unnecessary-copy-initialization)
  ASSERT_EQ(copy.num_outputs(), 3);
  EXPECT_EQ(copy.output_name(0), "q_ref");
  EXPECT_EQ(copy.output_name(1), "qdot_ref");
  EXPECT_EQ(copy.output_name(2), "qdd_ref");
  EXPECT_EQ(copy.num_inputs(), 0);
  Eigen::VectorXd a(3), b(3), c(3), d(3), e(3), f(3);
  original.Evaluate(1.7, a, b, c);
  copy.Evaluate(1.7, d, e, f);
  EXPECT_EQ(a, d);
  EXPECT_EQ(b, e);
  EXPECT_EQ(c, f);
}

TEST(SinusoidalTrajectoryTest, RejectsInvalidTerms) {
  using Term = SinusoidalTrajectory::Term;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(SinusoidalTrajectory(Eigen::Vector2d::Zero(), std::vector<Term>{{2, 1.0, 1.0, 0.0}}),
               std::invalid_argument);
  EXPECT_THROW(SinusoidalTrajectory(Eigen::Vector2d::Zero(), std::vector<Term>{{-1, 1.0, 1.0, 0.0}}),
               std::invalid_argument);
  EXPECT_THROW(SinusoidalTrajectory(Eigen::Vector2d::Zero(), std::vector<Term>{{0, nan, 1.0, 0.0}}),
               std::invalid_argument);
  EXPECT_THROW(SinusoidalTrajectory(Eigen::Vector2d::Zero(), std::vector<Term>{{0, 1.0, nan, 0.0}}),
               std::invalid_argument);
  EXPECT_THROW(SinusoidalTrajectory(Eigen::Vector2d::Zero(), std::vector<Term>{{0, 1.0, 1.0, nan}}),
               std::invalid_argument);
  EXPECT_THROW(SinusoidalTrajectory(Eigen::VectorXd(0), std::vector<Term>{}), std::invalid_argument);
  EXPECT_THROW(SinusoidalTrajectory(Eigen::Vector2d(0.0, nan), std::vector<Term>{}), std::invalid_argument);
}

TEST(SinusoidalTrajectoryTest, AnHourOfTicksLaterTheFigureEightIsWhereItWas) {
  // Long runs: the Simulator's time is tick * period (never an accumulated sum); after 720 laps of the
  // 5 s figure eight (3600 s at 100 Hz) the reference must equal the first lap's at the same tick of the lap.
  const SinusoidalTrajectory eight = SinusoidalTrajectory::PlanarFigureEight();
  constexpr double kPeriodSec = 0.01;
  constexpr std::int64_t kTicksPerLap = 500;
  Eigen::VectorXd q(2), qdot(2), qdd(2), q_first(2), qdot_first(2), qdd_first(2);
  for (std::int64_t tick = 360000 - kTicksPerLap; tick <= 360000; tick += 7) {
    eight.Evaluate(static_cast<double>(tick) * kPeriodSec, q, qdot, qdd);
    eight.Evaluate(static_cast<double>(tick % kTicksPerLap) * kPeriodSec, q_first, qdot_first, qdd_first);
    EXPECT_LT((q - q_first).cwiseAbs().maxCoeff(), 1e-11) << "tick " << tick;
    EXPECT_LT((qdot - qdot_first).cwiseAbs().maxCoeff(), 1e-11) << "tick " << tick;
    EXPECT_LT((qdd - qdd_first).cwiseAbs().maxCoeff(), 1e-11) << "tick " << tick;
  }
}

}  // namespace
}  // namespace idlearn
