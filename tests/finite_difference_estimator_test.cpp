#include "blocks/finite_difference_estimator.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"

namespace idlearn {
namespace {

constexpr double kDt = 0.01;

/// Per joint j: q_j(t) = c0_j + c1_j t + c2_j t^2 + c3_j t^3 (columns of `coefficients`, one row per joint).
struct Polynomial {
  Eigen::MatrixXd coefficients;  // joints x 4
  Eigen::VectorXd Value(double t) const {
    return coefficients.col(0) + t * coefficients.col(1) + t * t * coefficients.col(2) +
           t * t * t * coefficients.col(3);
  }
  Eigen::VectorXd Velocity(double t) const {
    return coefficients.col(1) + 2.0 * t * coefficients.col(2) + 3.0 * t * t * coefficients.col(3);
  }
  Eigen::VectorXd Acceleration(double t) const { return 2.0 * coefficients.col(2) + 6.0 * t * coefficients.col(3); }
};

/// Outputs "q" = the polynomial at the Context's time (reads no input).
class PolynomialSource final : public Block {
 public:
  explicit PolynomialSource(Polynomial p) : p_(std::move(p)) {
    DeclareOutputPort(
        "q", static_cast<int>(p_.coefficients.rows()),
        [this](const BlockContext& c, VectorView out) { out = p_.Value(c.time_sec()); }, DependsOn::Nothing());
  }

 private:
  Polynomial p_;
};

struct Samples {
  std::vector<double> time;
  std::vector<Eigen::VectorXd> qdot, qdd;
};

/// Feeds `p` sampled at the ticks into an estimator for `ticks` ticks; optionally sets the initial motion.
Samples RunEstimator(const Polynomial& p, int ticks, bool set_initial_motion) {
  const int joints = static_cast<int>(p.coefficients.rows());
  DiagramBuilder builder;
  auto& source = builder.Add<PolynomialSource>("source", p);
  auto& estimator = builder.Add<FiniteDifferenceEstimator>("estimator", joints, kDt);
  builder.Connect(source.output("q"), estimator.input("q"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  if (set_initial_motion)
    estimator.SetInitialMotion(simulator.context(), p.Value(0.0), p.Velocity(0.0), p.Acceleration(0.0));
  Samples samples;
  simulator.AddMonitor([&](const Context& c) {
    samples.time.push_back(c.time_sec());
    samples.qdot.push_back(c.output(estimator.output("qdot")));
    samples.qdd.push_back(c.output(estimator.output("qdd_actual")));
  });
  simulator.Initialize();
  for (int k = 0; k < ticks; ++k) simulator.Step();
  return samples;
}

/// q0(t) = 0.3 - 1.2 t + 2.5 t^2, q1(t) = -0.7 + 0.4 t - 0.8 t^2.
Polynomial TwoJointQuadratic() {
  Polynomial p;
  p.coefficients.resize(2, 4);
  p.coefficients << 0.3, -1.2, 2.5, 0.0,  //
      -0.7, 0.4, -0.8, 0.0;
  return p;
}

TEST(FiniteDifferenceEstimatorTest, ExactForQuadratics) {
  const Polynomial p = TwoJointQuadratic();
  const Samples s = RunEstimator(p, 50, false);
  for (int k = 2; k < 50; ++k) {
    const double t = s.time[k];
    ASSERT_EQ(t, k * kDt);
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(s.qdd[k][j], 2.0 * p.coefficients(j, 2), 1e-8) << "tick " << k;
      EXPECT_NEAR(s.qdot[k][j], p.Velocity(t - 0.5 * kDt)[j], 1e-11) << "tick " << k;
    }
  }
}

TEST(FiniteDifferenceEstimatorTest, AccelerationOfACubicIsTheCentralDifferenceOneTickBack) {
  Polynomial p;
  p.coefficients.resize(3, 4);
  p.coefficients << 0.3, -1.2, 2.5, 1.5,  //
      -0.7, 0.4, -0.8, -2.0,              //
      1.0, 0.0, 0.0, 0.5;
  const Samples s = RunEstimator(p, 60, false);
  for (int k = 2; k < 60; ++k) {
    const double t = s.time[k];
    for (int j = 0; j < 3; ++j) {
      // (q(t) - 2 q(t-dt) + q(t-2dt)) / dt^2 = q''(t - dt) exactly for cubics.
      const double expected = 6.0 * p.coefficients(j, 3) * (t - kDt) + 2.0 * p.coefficients(j, 2);
      EXPECT_NEAR(s.qdd[k][j], expected, 1e-8) << "tick " << k << " joint " << j;
      // (q(t) - q(t-dt)) / dt = q'(t - dt/2) + c3 dt^2 / 4 for cubics.
      const double velocity = p.Velocity(t - 0.5 * kDt)[j] + 0.25 * p.coefficients(j, 3) * kDt * kDt;
      EXPECT_NEAR(s.qdot[k][j], velocity, 1e-10) << "tick " << k << " joint " << j;
    }
  }
}

TEST(FiniteDifferenceEstimatorTest, InitialMotionMakesTheFirstTicksConsistent) {
  const Polynomial p = TwoJointQuadratic();
  const Samples with = RunEstimator(p, 3, true);
  for (int k = 0; k < 3; ++k) {
    for (int j = 0; j < 2; ++j) {
      // The constant-acceleration model through (q0, qdot0, qdd0) is the quadratic itself.
      EXPECT_NEAR(with.qdd[k][j], p.Acceleration(0.0)[j], 1e-8) << "tick " << k;
      EXPECT_NEAR(with.qdot[k][j], p.Velocity(k * kDt - 0.5 * kDt)[j], 1e-11) << "tick " << k;
    }
  }
  // Without it the history is zero: tick 0 sees a step from q = 0.
  const Samples without = RunEstimator(p, 1, false);
  EXPECT_NEAR(without.qdot[0][0], p.Value(0.0)[0] / kDt, 1e-9);
  EXPECT_NEAR(without.qdd[0][0], p.Value(0.0)[0] / (kDt * kDt), 1e-6);
}

TEST(FiniteDifferenceEstimatorTest, SetInitialMotionWritesTheDocumentedHistory) {
  DiagramBuilder builder;
  auto& source = builder.Add<PolynomialSource>("source", Polynomial{Eigen::MatrixXd::Zero(1, 4)});
  auto& estimator = builder.Add<FiniteDifferenceEstimator>("estimator", 1, kDt);
  builder.Connect(source.output("q"), estimator.input("q"));
  const Diagram diagram = builder.Build();
  auto context = diagram.CreateContext();
  const Eigen::VectorXd q0 = Eigen::VectorXd::Constant(1, 2.0), v0 = Eigen::VectorXd::Constant(1, -3.0),
                        a0 = Eigen::VectorXd::Constant(1, 5.0);
  estimator.SetInitialMotion(*context, q0, v0, a0);
  EXPECT_NEAR(context->discrete_state(estimator, DiscreteStateIndex{0})[0], 2.0 + 3.0 * kDt + 2.5 * kDt * kDt, 1e-14);
  EXPECT_NEAR(context->discrete_state(estimator, DiscreteStateIndex{1})[0], 2.0 + 6.0 * kDt + 10.0 * kDt * kDt, 1e-14);
  EXPECT_THROW(estimator.SetInitialMotion(*context, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2),
                                          Eigen::VectorXd::Zero(2)),
               std::invalid_argument);
}

TEST(FiniteDifferenceEstimatorTest, BothOutputsFeedThroughFromQ) {
  const FiniteDifferenceEstimator estimator(2, kDt);
  EXPECT_EQ(estimator.output_dependencies(0), std::vector<int>{0});
  EXPECT_EQ(estimator.output_dependencies(1), std::vector<int>{0});
  EXPECT_EQ(estimator.update_period_sec(), kDt);
}

TEST(FiniteDifferenceEstimatorTest, RejectsInvalidParameters) {
  EXPECT_THROW(FiniteDifferenceEstimator(0, kDt), std::invalid_argument);
  EXPECT_THROW(FiniteDifferenceEstimator(2, 0.0), std::invalid_argument);
  EXPECT_THROW(FiniteDifferenceEstimator(2, -kDt), std::invalid_argument);
  EXPECT_THROW(FiniteDifferenceEstimator(2, std::nan("")), std::invalid_argument);
}

}  // namespace
}  // namespace idlearn
