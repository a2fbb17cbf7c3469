// ChainInverseDynamicsModel: inverse of the plant's forward dynamics, gravity against the potential
// energy of tests/chain_kinematics_reference.h, no allocation per call.
#include "plants/chain_inverse_dynamics_model.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <iostream>
#include <memory>
#include <random>
#include <stdexcept>
#include <vector>

#include "plants/chain_plant.h"
#include "plants/kuka_lwr4_model.h"
#include "solvers/rigid_body_regressor.h"
#include "tests/allocation_counter.h"
#include "tests/chain_kinematics_reference.h"
#include "tests/error_message_assertions.h"
#include "tests/gravity_torque_check.h"
#include "tests/rigid_body_test_chains.h"

namespace idlearn {
namespace {

Eigen::VectorXd Uniform(std::mt19937& rng, double low, double high) {
  std::uniform_real_distribution<double> distribution(low, high);
  Eigen::VectorXd v(7);
  for (int i = 0; i < 7; ++i) v[i] = distribution(rng);
  return v;
}

TEST(ChainInverseDynamicsModelTest, InvertsThePlantsForwardDynamicsAtRandomStates) {
  const RigidBodyChain chain = KukaLwr4Chain();
  const ChainInverseDynamicsModel model(chain);
  const ChainPlant plant(chain);  // frictionless: the same rigid body
  const std::unique_ptr<BlockWorkspace> workspace = model.MakeWorkspace();
  std::mt19937 rng(7);
  double max_error = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = Uniform(rng, -2.5, 2.5), qdot = Uniform(rng, -2.0, 2.0), tau = Uniform(rng, -20, 20);
    const Eigen::VectorXd qdd = plant.CalcReferenceAcceleration(q, qdot, tau);  // Simbody's articulated body
    Eigen::VectorXd tau_back(7);
    model.CalcTorque(q, qdot, qdd, tau_back, workspace.get());
    max_error = std::max(max_error, (tau_back - tau).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(max_error, 1e-9);
  std::cout << "[ measured ] max |ID(FD(tau)) - tau| over 20 random states: " << max_error << " N m\n";
}

TEST(ChainInverseDynamicsModelTest, TorqueIsMassMatrixTimesAccelerationPlusBias) {
  const RigidBodyChain chain = KukaLwr4Chain();
  const ChainInverseDynamicsModel model(chain);
  std::mt19937 rng(11);
  const Eigen::VectorXd q = Uniform(rng, -2, 2), qdot = Uniform(rng, -1, 1), qdd = Uniform(rng, -3, 3);
  const Eigen::VectorXd bias = model.CalcTorque(q, qdot, Eigen::VectorXd::Zero(7));
  const Eigen::VectorXd expected = testing::CalcReferenceMassMatrix(chain, q) * qdd + bias;
  EXPECT_LT((model.CalcTorque(q, qdot, qdd) - expected).cwiseAbs().maxCoeff(), 1e-10);
}

TEST(ChainInverseDynamicsModelTest, GravityTorqueIsTheGradientOfThePotentialEnergy) {
  const RigidBodyChain chain = KukaLwr4Chain();
  const ChainInverseDynamicsModel model(chain);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 3; ++trial) {
    const Eigen::VectorXd q = Uniform(rng, -2.5, 2.5);
    testing::ExpectGravityTorqueIsThePotentialGradient(chain, q, model.CalcGravityTorque(q));
  }
  // Joint 1 (vertical axis) never carries weight.
  EXPECT_NEAR(model.CalcGravityTorque(Uniform(rng, -1, 1))[0], 0.0, 1e-12);
}

TEST(ChainInverseDynamicsModelTest, AgreesWithTheSolversNewtonEulerOnTheKukaAndOnRandomChains) {
  // Two independent implementations: Simbody's kinematics (this model) and the pure-Eigen recursive
  // Newton-Euler of solvers/rigid_body_regressor (the rigid-body fit's model), on the URDF arm and on random
  // chains with mixed axes, rotated joint frames, a prismatic joint and tilted gravity.
  std::mt19937 rng(2024);
  std::vector<RigidBodyChain> chains = {KukaLwr4Chain()};
  for (int n : {3, 4}) chains.push_back(testing::RandomChain(rng, n));
  for (const RigidBodyChain& chain : chains) {
    const ChainInverseDynamicsModel model(chain);
    auto workspace = model.MakeWorkspace();
    Eigen::VectorXd tau(chain.num_joints());
    for (int sample = 0; sample < 20; ++sample) {
      const testing::RandomJointState state = testing::RandomState(chain, rng);
      model.CalcTorque(state.q, state.qdot, state.qdd, tau, workspace.get());
      const Eigen::VectorXd reference = CalcInverseDynamics(chain, state.q, state.qdot, state.qdd);
      EXPECT_LT((tau - reference).cwiseAbs().maxCoeff(), 1e-10 * (1.0 + reference.cwiseAbs().maxCoeff()))
          << chain.num_joints() << " joints, sample " << sample << "\n"
          << tau.transpose() << "\n"
          << reference.transpose();
    }
  }
}

TEST(ChainInverseDynamicsModelTest, CalcTorqueDoesNotAllocate) {
  const ChainInverseDynamicsModel model(KukaLwr4Chain());
  const std::unique_ptr<BlockWorkspace> workspace = model.MakeWorkspace();
  std::mt19937 rng(5);
  const Eigen::VectorXd q = Uniform(rng, -2, 2), qdot = Uniform(rng, -1, 1), qdd = Uniform(rng, -3, 3);
  Eigen::VectorXd tau(7);
  model.CalcTorque(q, qdot, qdd, tau, workspace.get());
  std::int64_t allocations = 0;
  std::vector<double> micros;
  micros.reserve(1000);
  {
    idlearn::testing::ScopedAllocationCounter counter;
    for (int k = 0; k < 1000; ++k) {
      const auto start = std::chrono::steady_clock::now();
      model.CalcTorque(q, qdot, qdd, tau, workspace.get());
      micros.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  std::nth_element(micros.begin(), micros.begin() + 500, micros.end());
  std::cout << "[ measured ] ChainInverseDynamicsModel::CalcTorque median " << micros[500] << " us (7 DoF)\n";
}

TEST(ChainInverseDynamicsModelTest, RefusesWrongSizesAndForeignWorkspaces) {
  const ChainInverseDynamicsModel model(KukaLwr4Chain());
  const ChainInverseDynamicsModel other(KukaLwr4Chain());
  const std::unique_ptr<BlockWorkspace> foreign = other.MakeWorkspace();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  Eigen::VectorXd tau(7);
  EXPECT_THROWS_MESSAGE(model.CalcTorque(Eigen::VectorXd::Zero(6), zero, zero), std::invalid_argument, "q", "size 7",
                        "got 6");
  EXPECT_THROWS_MESSAGE(model.CalcTorque(zero, zero, zero, tau, foreign.get()), std::invalid_argument, "workspace");
  EXPECT_THROWS_MESSAGE(model.CalcTorque(zero, zero, zero, tau, nullptr), std::invalid_argument, "workspace");
  RigidBodyChain bad = KukaLwr4Chain();
  bad.joints[0].axis = Eigen::Vector3d(0, 0, 2);
  EXPECT_THROWS_MESSAGE(ChainInverseDynamicsModel{bad}, std::invalid_argument, "lwr_joint_1", "unit vector");
}

}  // namespace
}  // namespace idlearn
