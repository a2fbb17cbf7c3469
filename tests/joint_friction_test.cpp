#include "plants/joint_friction.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "tests/allocation_counter.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

// The friction law written out independently of the implementation.
double ReferenceFriction(double b, double fc, double fs, double vs, double v_eps, double v) {
  return b * v + (fc + (fs - fc) * std::exp(-(v / vs) * (v / vs))) * std::tanh(v / v_eps);
}

double ReferenceFriction(const JointFriction::Params& p, double v) {
  return ReferenceFriction(p.viscous, p.coulomb, p.static_friction, p.stribeck_velocity, p.smoothing_velocity, v);
}

Eigen::VectorXd SampleVelocities() {
  // Dense near zero (smoothing and Stribeck regions), sparser out to 2 m/s, both signs.
  std::vector<double> values;
  for (int k = -200; k <= 200; ++k) values.push_back(0.0005 * k);
  for (int k = -40; k <= 40; ++k) values.push_back(0.05 * k);
  return Eigen::Map<Eigen::VectorXd>(values.data(), static_cast<Eigen::Index>(values.size()));
}

double Evaluate(const JointFriction& friction, double v) {
  Eigen::VectorXd velocity(1), force(1);
  velocity << v;
  friction.Calc(velocity, force);
  return force[0];
}

TEST(JointFrictionTest, DefaultsAreThoseForThePlanarPointMass) {
  const JointFriction::Params p;
  EXPECT_EQ(p.viscous, 2.0);
  EXPECT_EQ(p.coulomb, 1.0);
  EXPECT_EQ(p.static_friction, 1.5);
  EXPECT_EQ(p.stribeck_velocity, 0.1);
  EXPECT_EQ(p.smoothing_velocity, 0.01);
  EXPECT_EQ(JointFriction().num_joints(), 0);
  EXPECT_EQ(JointFriction().params().coulomb, 1.0);
}

TEST(JointFrictionTest, MatchesClosedFormWithDefaultCoefficients) {
  const JointFriction friction;
  const Eigen::VectorXd v = SampleVelocities();
  Eigen::VectorXd f(v.size());
  friction.Calc(v, f);
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const double expected = ReferenceFriction(2.0, 1.0, 1.5, 0.1, 0.01, v[i]);
    EXPECT_NEAR(f[i], expected, 1e-14 * (1.0 + std::abs(expected))) << "v = " << v[i];
  }
}

TEST(JointFrictionTest, MatchesClosedFormWithOtherCoefficients) {
  JointFriction::Params p;
  p.viscous = 0.7;
  p.coulomb = 3.0;
  p.static_friction = 4.5;
  p.stribeck_velocity = 0.25;
  p.smoothing_velocity = 0.002;
  const JointFriction friction(p);
  const Eigen::VectorXd v = SampleVelocities();
  Eigen::VectorXd f(v.size());
  friction.Calc(v, f);
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    const double expected = ReferenceFriction(0.7, 3.0, 4.5, 0.25, 0.002, v[i]);
    EXPECT_NEAR(f[i], expected, 1e-14 * (1.0 + std::abs(expected))) << "v = " << v[i];
  }
}

TEST(JointFrictionTest, IsOddAndOpposesMotion) {
  const JointFriction friction;
  const Eigen::VectorXd v = SampleVelocities();
  Eigen::VectorXd f_plus(v.size()), f_minus(v.size());
  friction.Calc(v, f_plus);
  friction.Calc(-v, f_minus);
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    EXPECT_DOUBLE_EQ(f_minus[i], -f_plus[i]) << "v = " << v[i];
    if (v[i] != 0.0) {
      EXPECT_GT(f_plus[i] * v[i], 0.0) << "friction must have the sign of v = " << v[i];
    } else {
      EXPECT_EQ(f_plus[i], 0.0);
    }
  }
}

TEST(JointFrictionTest, LargeSpeedsTendToViscousPlusCoulomb) {
  const JointFriction friction;
  for (double v : {1.5, 3.0, 10.0, 100.0}) {
    // exp(-(v/vs)^2) <= exp(-225) and 1 - tanh(v/v_eps) <= 2 exp(-300): both vanish in double precision.
    EXPECT_NEAR(Evaluate(friction, v), 2.0 * v + 1.0, 1e-12 * v);
    EXPECT_NEAR(Evaluate(friction, -v), -(2.0 * v + 1.0), 1e-12 * v);
  }
}

TEST(JointFrictionTest, SlopeAtRestIsViscousPlusStaticOverSmoothing) {
  // d/dv [b v + (Fc + (Fs - Fc) exp(-(v/vs)^2)) tanh(v/v_eps)] at v = 0 is b + Fs / v_eps.
  const JointFriction friction;
  const double h = 1e-7;
  const double slope = (Evaluate(friction, h) - Evaluate(friction, -h)) / (2.0 * h);
  EXPECT_NEAR(slope, 2.0 + 1.5 / 0.01, 1e-5 * (2.0 + 1.5 / 0.01));
}

TEST(JointFrictionTest, BreakawayExceedsCoulombAtLowSpeed) {
  // At v = 5 v_eps = 0.05 m/s: tanh(5) ~ 0.99991 and exp(-0.25) ~ 0.7788, so the friction is above Fc + b v.
  const JointFriction friction;
  const double v = 0.05;
  EXPECT_GT(Evaluate(friction, v), 1.0 + 2.0 * v + 0.3);
  EXPECT_LT(Evaluate(friction, v), 1.5 + 2.0 * v);
}

TEST(JointFrictionTest, PerJointCoefficients) {
  JointFriction::Params a;
  JointFriction::Params b;
  b.viscous = 0.0;
  b.coulomb = 0.0;
  b.static_friction = 0.0;
  JointFriction::Params c;
  c.viscous = 5.0;
  c.coulomb = 0.2;
  c.static_friction = 0.2;
  const JointFriction friction(std::vector<JointFriction::Params>{a, b, c});
  EXPECT_EQ(friction.num_joints(), 3);
  Eigen::Vector3d v(0.03, -0.4, -0.2);
  Eigen::Vector3d f;
  friction.Calc(v, f);
  EXPECT_NEAR(f[0], ReferenceFriction(a, v[0]), 1e-14);
  EXPECT_EQ(f[1], 0.0);
  EXPECT_NEAR(f[2], ReferenceFriction(c, v[2]), 1e-14);
  EXPECT_EQ(friction.params(2).viscous, 5.0);
  EXPECT_THROW(friction.params(3), std::out_of_range);
  Eigen::Vector2d v2(0.1, 0.2), f2;
  EXPECT_THROW(friction.Calc(v2, f2), std::invalid_argument);
  EXPECT_THROW(JointFriction(std::vector<JointFriction::Params>{}), std::invalid_argument);
}

TEST(JointFrictionTest, SharedCoefficientsServeAnyNumberOfJoints) {
  const JointFriction friction;
  Eigen::VectorXd v(7), f(7);
  v << -1.0, -0.1, -0.01, 0.0, 0.01, 0.1, 1.0;
  friction.Calc(v, f);
  for (int i = 0; i < 7; ++i) EXPECT_NEAR(f[i], ReferenceFriction(JointFriction::Params{}, v[i]), 1e-14);
  Eigen::VectorXd wrong(6);
  EXPECT_THROW(friction.Calc(v, wrong), std::invalid_argument);
}

void ExpectRejected(const JointFriction::Params& p, const std::string& field) {
  EXPECT_THROWS_MESSAGE(JointFriction friction(p), std::invalid_argument, field);
}

TEST(JointFrictionTest, RejectsInvalidCoefficientsNamingTheField) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  JointFriction::Params p;
  p.viscous = -0.1;
  ExpectRejected(p, "viscous");
  p = {};
  p.viscous = nan;
  ExpectRejected(p, "viscous");
  p = {};
  p.coulomb = -1.0;
  ExpectRejected(p, "coulomb");
  p = {};
  p.static_friction = 0.5;  // below Fc = 1.0
  ExpectRejected(p, "static_friction");
  p = {};
  p.stribeck_velocity = 0.0;
  ExpectRejected(p, "stribeck_velocity");
  p = {};
  p.smoothing_velocity = 0.0;
  ExpectRejected(p, "smoothing_velocity");
  p = {};
  p.smoothing_velocity = std::numeric_limits<double>::infinity();
  ExpectRejected(p, "smoothing_velocity");
  p = {};
  p.coulomb = 2.0;
  p.static_friction = 2.0;  // Fs == Fc is allowed (no Stribeck peak)
  EXPECT_NO_THROW(JointFriction friction(p));
  p = {};
  p.viscous = -1.0;
  EXPECT_THROWS_MESSAGE(JointFriction friction(std::vector<JointFriction::Params>{JointFriction::Params{}, p}),
                        std::invalid_argument, "joint 1");
}

TEST(JointFrictionTest, CalcDoesNotAllocate) {
  const JointFriction friction;
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(7, -0.6, 0.6);
  Eigen::VectorXd f(7);
  double sum = 0.0;
  {
    testing::ScopedAllocationCounter counter;
    for (int k = 0; k < 100; ++k) {
      friction.Calc(v, f);
      sum += f.sum();
      v *= -1.0;
    }
    EXPECT_EQ(counter.count(), 0);
  }
  EXPECT_TRUE(std::isfinite(sum));
}

}  // namespace
}  // namespace idlearn
