// RecursiveNewtonEulerModel: the same torques as the Simbody-based ChainInverseDynamicsModel, M(q) as
// Simbody's calcM, gravity as the gradient of the potential energy, no allocation per call.
#include "blocks/models/recursive_newton_euler_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <iostream>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "plants/chain_inverse_dynamics_model.h"
#include "tests/allocation_counter.h"
#include "tests/error_message_assertions.h"
#include "tests/gravity_torque_check.h"
#include "tests/rigid_body_test_chains.h"

namespace idlearn {
namespace {

std::vector<RigidBodyChain> TestChains() {
  std::mt19937 rng(31);
  std::vector<RigidBodyChain> chains = {testing::KukaLwr4Chain()};
  for (int n : {1, 3, 4, 7}) chains.push_back(testing::RandomChain(rng, n));
  return chains;
}

TEST(RecursiveNewtonEulerModelTest, AgreesWithSimbodysKinematicsOnTheKukaAndOnRandomChains) {
  std::mt19937 rng(8);
  double worst = 0.0;
  for (const RigidBodyChain& chain : TestChains()) {
    const RecursiveNewtonEulerModel model(chain);
    const ChainInverseDynamicsModel simbody(chain);
    const std::unique_ptr<BlockWorkspace> workspace = model.MakeWorkspace();
    const std::unique_ptr<BlockWorkspace> simbody_workspace = simbody.MakeWorkspace();
    Eigen::VectorXd tau(chain.num_joints()), reference(chain.num_joints());
    for (int sample = 0; sample < 50; ++sample) {
      const testing::RandomJointState state = testing::RandomState(chain, rng);
      model.CalcTorque(state.q, state.qdot, state.qdd, tau, workspace.get());
      simbody.CalcTorque(state.q, state.qdot, state.qdd, reference, simbody_workspace.get());
      const double error = (tau - reference).cwiseAbs().maxCoeff() / (1.0 + reference.cwiseAbs().maxCoeff());
      worst = std::max(worst, error);
      EXPECT_LT(error, 1e-12) << chain.num_joints() << " joints, sample " << sample << "\n"
                              << tau.transpose() << "\n"
                              << reference.transpose();
    }
  }
  std::cout << "[ measured ] max |tau_RNE - tau_Simbody| / (1 + |tau|) over 250 states of 5 chains: " << worst << "\n";
}

TEST(RecursiveNewtonEulerModelTest, TorqueIsSimbodysMassMatrixTimesAccelerationPlusBias) {
  std::mt19937 rng(12);
  for (const RigidBodyChain& chain : TestChains()) {
    const int n = chain.num_joints();
    const RecursiveNewtonEulerModel model(chain);
    const ChainInverseDynamicsModel simbody(chain);
    const testing::RandomJointState state = testing::RandomState(chain, rng);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
    const Eigen::VectorXd at_rest = model.CalcTorque(state.q, zero, zero);
    Eigen::MatrixXd mass(n, n);
    for (int j = 0; j < n; ++j) mass.col(j) = model.CalcTorque(state.q, zero, Eigen::VectorXd::Unit(n, j)) - at_rest;
    const Eigen::MatrixXd calc_m = simbody.CalcMassMatrix(state.q);
    EXPECT_LT((mass - calc_m).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + calc_m.cwiseAbs().maxCoeff())) << n << " joints";
    EXPECT_LT((mass - mass.transpose()).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + calc_m.cwiseAbs().maxCoeff()));
    // tau is affine in qdd with that matrix.
    const Eigen::VectorXd bias = model.CalcTorque(state.q, state.qdot, zero);
    EXPECT_LT((model.CalcTorque(state.q, state.qdot, state.qdd) - (mass * state.qdd + bias)).cwiseAbs().maxCoeff(),
              1e-10)
        << n << " joints";
  }
}

TEST(RecursiveNewtonEulerModelTest, GravityTorqueIsTheGradientOfThePotentialEnergy) {
  const RigidBodyChain chain = testing::KukaLwr4Chain();
  const RecursiveNewtonEulerModel model(chain);
  std::mt19937 rng(3);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = testing::RandomState(chain, rng).q;
    testing::ExpectGravityTorqueIsThePotentialGradient(chain, q, model.CalcTorque(q, zero, zero));
  }
}

TEST(RecursiveNewtonEulerModelTest, CalcTorqueDoesNotAllocate) {
  const RigidBodyChain chain = testing::KukaLwr4Chain();
  const RecursiveNewtonEulerModel model(chain);
  const std::unique_ptr<BlockWorkspace> workspace = model.MakeWorkspace();
  std::mt19937 rng(5);
  const testing::RandomJointState state = testing::RandomState(chain, rng);
  Eigen::VectorXd tau(7);
  std::int64_t allocations = 0;
  {
    idlearn::testing::ScopedAllocationCounter counter;
    for (int k = 0; k < 1000; ++k) model.CalcTorque(state.q, state.qdot, state.qdd, tau, workspace.get());
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(tau.allFinite());
}

TEST(RecursiveNewtonEulerModelTest, RefusesWrongSizesForeignWorkspacesAndInvalidChains) {
  const RecursiveNewtonEulerModel model(testing::KukaLwr4Chain());
  const RecursiveNewtonEulerModel other(testing::KukaLwr4Chain());
  const std::unique_ptr<BlockWorkspace> workspace = model.MakeWorkspace();
  const std::unique_ptr<BlockWorkspace> foreign = other.MakeWorkspace();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  Eigen::VectorXd tau(7), short_tau(6);
  EXPECT_THROWS_MESSAGE(model.CalcTorque(Eigen::VectorXd::Zero(6), zero, zero), std::invalid_argument,
                        "RecursiveNewtonEulerModel", "one entry per joint (7)", "got 6");
  EXPECT_THROWS_MESSAGE(model.CalcTorque(zero, zero, zero, short_tau, workspace.get()), std::invalid_argument, "tau",
                        "(7)", "got 6");
  EXPECT_THROWS_MESSAGE(model.CalcTorque(zero, zero, zero, tau, foreign.get()), std::invalid_argument, "workspace");
  EXPECT_THROWS_MESSAGE(model.CalcTorque(zero, zero, zero, tau, nullptr), std::invalid_argument, "workspace");
  const ChainInverseDynamicsModel simbody(testing::KukaLwr4Chain());
  const std::unique_ptr<BlockWorkspace> simbody_workspace = simbody.MakeWorkspace();
  EXPECT_THROWS_MESSAGE(model.CalcTorque(zero, zero, zero, tau, simbody_workspace.get()), std::invalid_argument,
                        "workspace");
  RigidBodyChain bad = testing::KukaLwr4Chain();
  bad.joints[2].link.mass_kg = 0.0;
  EXPECT_THROWS_MESSAGE(RecursiveNewtonEulerModel{bad}, std::invalid_argument, "RecursiveNewtonEulerModel",
                        "lwr_joint_3", "mass");
  EXPECT_THROWS_MESSAGE(RecursiveNewtonEulerModel{RigidBodyChain{}}, std::invalid_argument, "no joints");
}

}  // namespace
}  // namespace idlearn
