#include "solvers/rigid_body_regressor.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

#include "tests/error_message_assertions.h"
#include "tests/rigid_body_test_chains.h"

namespace idlearn {
namespace {

using testing::KukaLwr4Chain;
using testing::RandomChain;
using testing::RandomJointState;
using testing::RandomState;

/// A chain of one joint whose child link has the given inertia.
RigidBodyChain OneJointChain(ChainJointType type, const Eigen::Vector3d& axis, const LinkInertia& link,
                             const Eigen::Vector3d& gravity) {
  RigidBodyChain chain;
  ChainJoint joint;
  joint.type = type;
  joint.axis = axis;
  joint.link = link;
  chain.joints.push_back(joint);
  chain.gravity_m_per_s2 = gravity;
  return chain;
}

double MaxAbs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

// ---- Parameter conversions ----

TEST(RigidBodyRegressorTest, InertialParametersFollowTheParallelAxisTheoremInTheDocumentedOrder) {
  LinkInertia link;
  link.mass_kg = 2.0;
  link.com_m = Eigen::Vector3d(0.1, -0.2, 0.3);
  link.inertia_com << 0.05, 0.001, -0.002, 0.001, 0.04, 0.003, -0.002, 0.003, 0.03;
  const LinkInertialParameters pi = InertialParameters(link);
  // Written out by hand: I_o = I_c + m (|c|^2 E - c c^T); |c|^2 = 0.14.
  LinkInertialParameters expected;
  expected << 2.0, 0.2, -0.4, 0.6,  //
      0.05 + 2.0 * (0.14 - 0.01),   // I_xx
      0.001 - 2.0 * (0.1 * -0.2),   // I_xy
      -0.002 - 2.0 * (0.1 * 0.3),   // I_xz
      0.04 + 2.0 * (0.14 - 0.04),   // I_yy
      0.003 - 2.0 * (-0.2 * 0.3),   // I_yz
      0.03 + 2.0 * (0.14 - 0.09);   // I_zz
  EXPECT_LT((pi - expected).cwiseAbs().maxCoeff(), 1e-15);

  const LinkInertia back = ToLinkInertia(pi);
  EXPECT_DOUBLE_EQ(back.mass_kg, 2.0);
  EXPECT_LT((back.com_m - link.com_m).norm(), 1e-15);
  EXPECT_LT(MaxAbs(back.inertia_com - link.inertia_com), 1e-15);
}

TEST(RigidBodyRegressorTest, ParameterVectorRoundTripsThroughTheChain) {
  std::mt19937 rng(11);
  const RigidBodyChain chain = RandomChain(rng, 4);
  const Eigen::VectorXd pi = InertialParameterVector(chain);
  ASSERT_EQ(pi.size(), 40);
  EXPECT_DOUBLE_EQ(pi(20), chain.joints[2].link.mass_kg);
  const RigidBodyChain copy = WithInertialParameters(chain, pi);
  for (int i = 0; i < 4; ++i) {
    EXPECT_NEAR(copy.joints[i].link.mass_kg, chain.joints[i].link.mass_kg, 1e-15);
    EXPECT_LT((copy.joints[i].link.com_m - chain.joints[i].link.com_m).norm(), 1e-14);
    EXPECT_LT(MaxAbs(copy.joints[i].link.inertia_com - chain.joints[i].link.inertia_com), 1e-14);
  }
}

TEST(RigidBodyRegressorTest, ConversionsRejectInvalidInput) {
  LinkInertialParameters massless = LinkInertialParameters::Zero();
  EXPECT_THROWS_MESSAGE(ToLinkInertia(massless), std::invalid_argument, "mass", "> 0");
  Eigen::VectorXd two_links = Eigen::VectorXd::Ones(20);
  two_links(10) = -1.0;
  EXPECT_THROWS_MESSAGE(ToLinkInertias(two_links), std::invalid_argument, "link 1", "mass");
  EXPECT_THROWS_MESSAGE(ToLinkInertias(Eigen::VectorXd::Ones(15)), std::invalid_argument, "10 entries per link", "15");
  EXPECT_THROWS_MESSAGE(WithInertialParameters(KukaLwr4Chain(), Eigen::VectorXd::Ones(60)), std::invalid_argument, "70",
                        "60");
}

TEST(RigidBodyRegressorTest, PhysicalConsistencyIsPositiveMassAndTheTriangleInequality) {
  for (const ChainJoint& joint : KukaLwr4Chain().joints) EXPECT_TRUE(IsPhysicallyConsistent(joint.link));
  LinkInertia link;
  link.mass_kg = 1.0;
  link.inertia_com = Eigen::Vector3d(1.0, 1.0, 1.9).asDiagonal();
  EXPECT_TRUE(IsPhysicallyConsistent(link));
  link.inertia_com(2, 2) = 2.1;  // 1 + 1 < 2.1: no mass distribution has these moments
  EXPECT_FALSE(IsPhysicallyConsistent(link));
  link.inertia_com(2, 2) = 1.0;
  link.mass_kg = 0.0;
  EXPECT_FALSE(IsPhysicallyConsistent(link));
  link.mass_kg = 1.0;
  link.inertia_com(0, 1) = 0.1;  // not symmetric
  EXPECT_FALSE(IsPhysicallyConsistent(link));

  // The pseudo-inertia of a point mass m at c is m [c; 1] [c; 1]^T (singular: the limit of consistency).
  LinkInertia point;
  point.mass_kg = 3.0;
  point.com_m = Eigen::Vector3d(0.1, 0.2, -0.3);
  const Eigen::Vector4d homogeneous(0.1, 0.2, -0.3, 1.0);
  EXPECT_LT(MaxAbs(PseudoInertia(point) - 3.0 * homogeneous * homogeneous.transpose()), 1e-15);
}

// ---- Closed forms ----

TEST(RigidBodyRegressorTest, OneLinkPendulumMatchesItsClosedForm) {
  // Axis x, COM at distance l below the joint (-z) when q = 0, gravity -z: the link swings in the y-z plane and
  // tau = (I_xx + m l^2) qdd + m g l sin q (q = 0 hanging down). Products of inertia must not matter.
  const double m = 1.7, l = 0.45, g = 9.81, inertia_xx = 0.03;
  LinkInertia link;
  link.mass_kg = m;
  link.com_m = Eigen::Vector3d(0.0, 0.0, -l);
  link.inertia_com << inertia_xx, 0.002, -0.001, 0.002, 0.025, 0.003, -0.001, 0.003, 0.02;
  const RigidBodyChain chain =
      OneJointChain(ChainJointType::kRevolute, Eigen::Vector3d::UnitX(), link, Eigen::Vector3d(0, 0, -g));
  const Eigen::VectorXd pi = InertialParameterVector(chain);
  for (const double q : {-2.5, -0.7, 0.0, 0.3, 1.9}) {
    for (const double qdot : {-3.0, 0.0, 2.0}) {
      for (const double qdd : {-5.0, 0.0, 1.5}) {
        const Eigen::VectorXd qv = Eigen::VectorXd::Constant(1, q), qdotv = Eigen::VectorXd::Constant(1, qdot),
                              qddv = Eigen::VectorXd::Constant(1, qdd);
        const double expected = (inertia_xx + m * l * l) * qdd + m * g * l * std::sin(q);
        EXPECT_NEAR(CalcInverseDynamics(chain, qv, qdotv, qddv)(0), expected, 1e-13);
        EXPECT_NEAR((CalcRegressor(chain, qv, qdotv, qddv) * pi)(0), expected, 1e-13);
      }
    }
  }
}

TEST(RigidBodyRegressorTest, PrismaticJointAgainstGravityMatchesItsClosedForm) {
  // A vertical slider: tau = m (qdd + g) whatever q, qdot and the COM.
  LinkInertia link;
  link.mass_kg = 2.5;
  link.com_m = Eigen::Vector3d(0.1, -0.05, 0.2);
  link.inertia_com = Eigen::Vector3d(0.02, 0.03, 0.04).asDiagonal();
  const RigidBodyChain chain =
      OneJointChain(ChainJointType::kPrismatic, Eigen::Vector3d::UnitZ(), link, Eigen::Vector3d(0, 0, -9.81));
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(1, 0.3), qdot = Eigen::VectorXd::Constant(1, -0.8),
                        qdd = Eigen::VectorXd::Constant(1, 1.2);
  EXPECT_NEAR(CalcInverseDynamics(chain, q, qdot, qdd)(0), 2.5 * (1.2 + 9.81), 1e-13);
  EXPECT_NEAR((CalcRegressor(chain, q, qdot, qdd) * InertialParameterVector(chain))(0), 2.5 * (1.2 + 9.81), 1e-13);
}

TEST(RigidBodyRegressorTest, TwoLinkPlanarArmMatchesTheTextbookEquations) {
  // Spong, Hutchinson & Vidyasagar, "Robot Modeling and Control", 7.4.2: links along x, joints about z,
  // gravity -y, angles from the x axis; lc = COM distance along the link, I = inertia about z at the COM.
  const double m1 = 1.3, m2 = 0.9, l1 = 0.5, lc1 = 0.22, lc2 = 0.31, i1 = 0.04, i2 = 0.025, g = 9.81;
  RigidBodyChain chain;
  chain.gravity_m_per_s2 = Eigen::Vector3d(0.0, -g, 0.0);
  ChainJoint shoulder;
  shoulder.axis = Eigen::Vector3d::UnitZ();
  shoulder.link.mass_kg = m1;
  shoulder.link.com_m = Eigen::Vector3d(lc1, 0.0, 0.0);
  shoulder.link.inertia_com = Eigen::Vector3d(0.01, 0.03, i1).asDiagonal();
  ChainJoint elbow = shoulder;
  elbow.origin_m = Eigen::Vector3d(l1, 0.0, 0.0);
  elbow.link.mass_kg = m2;
  elbow.link.com_m = Eigen::Vector3d(lc2, 0.0, 0.0);
  elbow.link.inertia_com = Eigen::Vector3d(0.005, 0.021, i2).asDiagonal();
  chain.joints = {shoulder, elbow};
  const Eigen::VectorXd pi = InertialParameterVector(chain);

  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uniform(-2.0, 2.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector2d q(uniform(rng), uniform(rng)), qdot(uniform(rng), uniform(rng)),
        qdd(uniform(rng), uniform(rng));
    Eigen::Matrix2d mass;
    mass(0, 0) = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * std::cos(q(1))) + i1 + i2;
    mass(0, 1) = mass(1, 0) = m2 * (lc2 * lc2 + l1 * lc2 * std::cos(q(1))) + i2;
    mass(1, 1) = m2 * lc2 * lc2 + i2;
    const double h = -m2 * l1 * lc2 * std::sin(q(1));
    const Eigen::Vector2d coriolis(h * qdot(1) * qdot(1) + 2 * h * qdot(0) * qdot(1), -h * qdot(0) * qdot(0));
    const Eigen::Vector2d gravity((m1 * lc1 + m2 * l1) * g * std::cos(q(0)) + m2 * lc2 * g * std::cos(q(0) + q(1)),
                                  m2 * lc2 * g * std::cos(q(0) + q(1)));
    const Eigen::Vector2d expected = mass * qdd + coriolis + gravity;
    EXPECT_LT((CalcInverseDynamics(chain, q, qdot, qdd) - expected).norm(), 1e-12) << "trial " << trial;
    EXPECT_LT((CalcRegressor(chain, q, qdot, qdd) * pi - expected).norm(), 1e-12) << "trial " << trial;
  }
}

// ---- Regressor against Newton-Euler on 3-D chains ----

void ExpectRegressorMatchesNewtonEuler(const RigidBodyChain& chain, std::mt19937& rng, double tolerance) {
  const Eigen::VectorXd pi = InertialParameterVector(chain);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    const RandomJointState state = RandomState(chain, rng);
    const Eigen::VectorXd tau = CalcInverseDynamics(chain, state.q, state.qdot, state.qdd);
    const Eigen::MatrixXd y = CalcRegressor(chain, state.q, state.qdot, state.qdd);
    worst = std::max(worst, (y * pi - tau).cwiseAbs().maxCoeff() / std::max(1.0, tau.cwiseAbs().maxCoeff()));
    // Upper block triangular: joint j does not feel the links before it.
    for (int j = 1; j < chain.num_joints(); ++j) EXPECT_EQ(MaxAbs(y.block(j, 0, 1, 10 * j)), 0.0);
  }
  EXPECT_LT(worst, tolerance);
}

TEST(RigidBodyRegressorTest, RegressorTimesParametersIsNewtonEulerOnRandomChains) {
  std::mt19937 rng(7);
  for (const int num_joints : {3, 4}) {
    SCOPED_TRACE(num_joints);
    const RigidBodyChain chain = RandomChain(rng, num_joints);
    ExpectRegressorMatchesNewtonEuler(chain, rng, 1e-13);
  }
}

TEST(RigidBodyRegressorTest, RegressorTimesParametersIsNewtonEulerOnTheKukaChain) {
  std::mt19937 rng(8);
  ExpectRegressorMatchesNewtonEuler(KukaLwr4Chain(), rng, 1e-13);
}

TEST(RigidBodyRegressorTest, RegressorColumnsAreTheDerivativesOfNewtonEulerTorques) {
  // Central differences of tau(pi) computed by Newton-Euler from perturbed LinkInertia values; tau is linear in
  // pi, so the differences equal the columns up to rounding for any step.
  std::mt19937 rng(21);
  const RigidBodyChain chain = RandomChain(rng, 4);
  const Eigen::VectorXd pi = InertialParameterVector(chain);
  for (int trial = 0; trial < 3; ++trial) {
    const RandomJointState state = RandomState(chain, rng);
    const Eigen::MatrixXd y = CalcRegressor(chain, state.q, state.qdot, state.qdd);
    for (int column = 0; column < pi.size(); ++column) {
      const double step = 1e-2 * std::max(0.1, std::abs(pi(column)));
      Eigen::VectorXd plus = pi, minus = pi;
      plus(column) += step;
      minus(column) -= step;
      const Eigen::VectorXd difference =
          (CalcInverseDynamics(WithInertialParameters(chain, plus), state.q, state.qdot, state.qdd) -
           CalcInverseDynamics(WithInertialParameters(chain, minus), state.q, state.qdot, state.qdd)) /
          (2.0 * step);
      EXPECT_LT((difference - y.col(column)).cwiseAbs().maxCoeff(), 1e-10 * std::max(1.0, y.col(column).norm()))
          << "column " << column << " trial " << trial;
    }
  }
}

TEST(RigidBodyRegressorTest, MassMatrixFromTheRegressorIsSymmetricPositiveDefinite) {
  std::mt19937 rng(5);
  for (RigidBodyChain chain : {KukaLwr4Chain(), RandomChain(rng, 4)}) {
    chain.gravity_m_per_s2.setZero();
    const int n = chain.num_joints();
    const Eigen::VectorXd pi = InertialParameterVector(chain);
    for (int trial = 0; trial < 10; ++trial) {
      const Eigen::VectorXd q = RandomState(chain, rng).q, zero = Eigen::VectorXd::Zero(n);
      Eigen::MatrixXd mass(n, n);
      for (int j = 0; j < n; ++j) mass.col(j) = CalcRegressor(chain, q, zero, Eigen::VectorXd::Unit(n, j)) * pi;
      EXPECT_LT(MaxAbs(mass - mass.transpose()), 1e-14 * MaxAbs(mass));
      const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eigen(mass);
      EXPECT_GT(eigen.eigenvalues().minCoeff(), 0.0) << "trial " << trial;
    }
  }
}

// ---- Energy balance: an independent check of the kinematics (poses only, differentiated numerically) ----

/// World poses of every link frame at q, composed directly from the joint definitions.
std::vector<Eigen::Isometry3d> LinkPoses(const RigidBodyChain& chain, const Eigen::VectorXd& q) {
  std::vector<Eigen::Isometry3d> poses;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int i = 0; i < chain.num_joints(); ++i) {
    const ChainJoint& joint = chain.joints[i];
    Eigen::Isometry3d joint_frame = Eigen::Isometry3d::Identity();
    joint_frame.linear() = joint.rotation;
    joint_frame.translation() = joint.origin_m;
    Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();
    if (joint.type == ChainJointType::kRevolute) {
      motion.linear() = Eigen::AngleAxisd(q(i), joint.axis).toRotationMatrix();
    } else {
      motion.translation() = joint.axis * q(i);
    }
    pose = pose * joint_frame * motion;
    poses.push_back(pose);
  }
  return poses;
}

/// Kinetic plus potential energy at time t on the path q(t) = a + b sin(w t + phi), link velocities by central
/// differences of the poses.
double Energy(const RigidBodyChain& chain, const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& w,
              const Eigen::VectorXd& phi, double t) {
  const auto path = [&](double time) {
    return (a.array() + b.array() * (w.array() * time + phi.array()).sin()).matrix();
  };
  const double h = 1e-5;
  const std::vector<Eigen::Isometry3d> now = LinkPoses(chain, path(t)), after = LinkPoses(chain, path(t + h)),
                                       before = LinkPoses(chain, path(t - h));
  double energy = 0.0;
  for (int i = 0; i < chain.num_joints(); ++i) {
    const LinkInertia& link = chain.joints[i].link;
    const Eigen::Vector3d com = now[i] * link.com_m;
    const Eigen::Vector3d com_velocity = (after[i] * link.com_m - before[i] * link.com_m) / (2.0 * h);
    const Eigen::Matrix3d rotation_rate = (after[i].linear() - before[i].linear()) / (2.0 * h);
    const Eigen::Matrix3d spin = rotation_rate * now[i].linear().transpose();  // skew(omega), world axes
    const Eigen::Vector3d omega(spin(2, 1), spin(0, 2), spin(1, 0));
    const Eigen::Matrix3d inertia_world = now[i].linear() * link.inertia_com * now[i].linear().transpose();
    energy += 0.5 * link.mass_kg * com_velocity.squaredNorm() + 0.5 * omega.dot(inertia_world * omega) -
              link.mass_kg * chain.gravity_m_per_s2.dot(com);
  }
  return energy;
}

TEST(RigidBodyRegressorTest, JointPowerEqualsTheRateOfChangeOfEnergy) {
  // qdot^T tau = dE/dt along any path, for torques without friction. Checks the velocity and acceleration
  // propagation (mixed axes, a prismatic joint, rotated joint frames) against energies computed from poses.
  std::mt19937 rng(17);
  for (const RigidBodyChain& chain : {RandomChain(rng, 4), KukaLwr4Chain()}) {
    const int n = chain.num_joints();
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    const auto random_vector = [&](double low, double high) {
      Eigen::VectorXd v(n);
      for (int i = 0; i < n; ++i) v(i) = low + 0.5 * (uniform(rng) + 1.0) * (high - low);
      return v;
    };
    const Eigen::VectorXd a = random_vector(-0.5, 0.5), b = random_vector(-0.8, 0.8), w = random_vector(1.0, 2.0),
                          phi = random_vector(-3.0, 3.0);
    const Eigen::VectorXd pi = InertialParameterVector(chain);
    for (const double t : {0.0, 0.37, 1.2}) {
      const Eigen::VectorXd q = (a.array() + b.array() * (w.array() * t + phi.array()).sin()).matrix();
      const Eigen::VectorXd qdot = (b.array() * w.array() * (w.array() * t + phi.array()).cos()).matrix();
      const Eigen::VectorXd qdd = (-b.array() * w.array().square() * (w.array() * t + phi.array()).sin()).matrix();
      const double power = qdot.dot(CalcRegressor(chain, q, qdot, qdd) * pi);
      const double dt = 1e-3;
      const double energy_rate = (-Energy(chain, a, b, w, phi, t + 2 * dt) + 8 * Energy(chain, a, b, w, phi, t + dt) -
                                  8 * Energy(chain, a, b, w, phi, t - dt) + Energy(chain, a, b, w, phi, t - 2 * dt)) /
                                 (12 * dt);
      EXPECT_NEAR(power, energy_rate, 1e-5 * std::max(1.0, std::abs(power))) << chain.name << " t " << t;
    }
  }
}

// ---- Errors ----

TEST(RigidBodyRegressorTest, SizeMismatchesAreReported) {
  const RigidBodyChain chain = KukaLwr4Chain();
  const Eigen::VectorXd seven = Eigen::VectorXd::Zero(7), six = Eigen::VectorXd::Zero(6);
  Eigen::MatrixXd y(7, 70), wrong(7, 69);
  EXPECT_THROWS_MESSAGE(CalcRegressor(chain, seven, six, seven, y), std::invalid_argument, "CalcRegressor", "(7)",
                        "7, 6, 7");
  EXPECT_THROWS_MESSAGE(CalcRegressor(chain, seven, seven, seven, wrong), std::invalid_argument, "7 x 70", "7 x 69");
  EXPECT_THROWS_MESSAGE(CalcInverseDynamics(chain, seven, seven, six), std::invalid_argument, "CalcInverseDynamics",
                        "7, 7, 6");
}

}  // namespace
}  // namespace idlearn
