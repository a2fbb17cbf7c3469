#pragma once
/// @file
/// Test helper: a model's gravity torque against the gradient of the chain's potential energy
/// (tests/chain_kinematics_reference.h), by central differences.

#include <gtest/gtest.h>

#include <Eigen/Core>

#include "solvers/rigid_body_chain.h"
#include "tests/chain_kinematics_reference.h"

namespace idlearn::testing {

/// Expects gravity_torque(i) = dV/dq_i at q for every joint i (central differences with a step of 1e-6, to 1e-7).
inline void ExpectGravityTorqueIsThePotentialGradient(const RigidBodyChain& chain, const Eigen::VectorXd& q,
                                                      const Eigen::VectorXd& gravity_torque) {
  constexpr double kStep = 1e-6;
  for (int i = 0; i < chain.num_joints(); ++i) {
    Eigen::VectorXd plus = q, minus = q;
    plus[i] += kStep;
    minus[i] -= kStep;
    const double dV = (CalcPotentialEnergy(chain, plus) - CalcPotentialEnergy(chain, minus)) / (2.0 * kStep);
    EXPECT_NEAR(gravity_torque[i], dV, 1e-7) << "joint " << i + 1;
  }
}

}  // namespace idlearn::testing
