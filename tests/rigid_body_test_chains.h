#pragma once
/// @file
/// Chains shared by the rigid-body regressor and parameter-fit tests: the nominal 7-DoF KUKA LWR 4+ (the
/// plants' URDF model), random chains with mixed axes, offsets and joint types, and random
/// physically consistent links and joint states.

#include <Eigen/Geometry>
#include <cmath>
#include <random>
#include <string>

#include "plants/kuka_lwr4_model.h"
#include "solvers/rigid_body_chain.h"

namespace idlearn::testing {

inline constexpr double kDegree = 3.14159265358979323846 / 180.0;

/// The nominal KUKA LWR 4+ as the plants read it from plants/models/kuka_lwr4.urdf (the parameter table).
inline RigidBodyChain KukaLwr4Chain() { return ::idlearn::KukaLwr4Chain(); }

/// A uniformly distributed rotation (from a normalised Gaussian quaternion).
inline Eigen::Matrix3d RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  Eigen::Quaterniond rotation(normal(rng), normal(rng), normal(rng), normal(rng));
  return rotation.normalized().toRotationMatrix();
}

/// A physically consistent link: mass in [0.5, 3] kg, COM within 0.15 m of the origin, the inertia of a solid
/// box with random sides in [0.03, 0.4] m, turned by a random rotation.
inline LinkInertia RandomLinkInertia(std::mt19937& rng) {
  std::uniform_real_distribution<double> mass(0.5, 3.0), offset(-0.15, 0.15), side(0.03, 0.4);
  LinkInertia link;
  link.mass_kg = mass(rng);
  link.com_m = Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
  const double a = side(rng), b = side(rng), c = side(rng);
  const Eigen::Vector3d moments = link.mass_kg / 12.0 * Eigen::Vector3d(b * b + c * c, a * a + c * c, a * a + b * b);
  const Eigen::Matrix3d rotation = RandomRotation(rng);
  link.inertia_com = rotation * moments.asDiagonal() * rotation.transpose();
  link.inertia_com = 0.5 * (link.inertia_com + link.inertia_com.transpose()).eval();
  return link;
}

/// A random chain of `num_joints` joints: each joint frame offset by up to 0.3 m and turned by a random rotation,
/// axes alternating between a random unit vector and a signed coordinate axis, joint 1 (0-based) prismatic, the
/// others revolute; random consistent links; gravity -9.81 m/s^2 along a tilted direction.
inline RigidBodyChain RandomChain(std::mt19937& rng, int num_joints) {
  std::uniform_real_distribution<double> offset(-0.3, 0.3);
  std::normal_distribution<double> normal;
  RigidBodyChain chain;
  chain.name = "random";
  for (int i = 0; i < num_joints; ++i) {
    ChainJoint joint;
    joint.name = "joint_" + std::to_string(i);
    joint.link_name = "link_" + std::to_string(i + 1);
    joint.type = i == 1 ? ChainJointType::kPrismatic : ChainJointType::kRevolute;
    joint.origin_m = Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
    joint.rotation = RandomRotation(rng);
    if (i % 2 == 0) {
      joint.axis = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    } else {
      joint.axis = Eigen::Vector3d::Zero();
      joint.axis((i / 2) % 3) = i % 4 == 1 ? -1.0 : 1.0;
    }
    joint.position_lower = -2.0;
    joint.position_upper = 2.0;
    joint.link = RandomLinkInertia(rng);
    chain.joints.push_back(joint);
  }
  chain.gravity_m_per_s2 = 9.81 * Eigen::Vector3d(0.2, -0.1, -1.0).normalized();
  return chain;
}

/// A random joint state: q uniform within the joint limits, qdot in [-1.5, 1.5] rad/s, qdd in [-4, 4] rad/s^2.
struct RandomJointState {
  Eigen::VectorXd q, qdot, qdd;
};
inline RandomJointState RandomState(const RigidBodyChain& chain, std::mt19937& rng) {
  const int n = chain.num_joints();
  std::uniform_real_distribution<double> unit(0.0, 1.0), velocity(-1.5, 1.5), acceleration(-4.0, 4.0);
  RandomJointState state{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (int i = 0; i < n; ++i) {
    const ChainJoint& joint = chain.joints[i];
    state.q(i) = joint.position_lower + unit(rng) * (joint.position_upper - joint.position_lower);
    state.qdot(i) = velocity(rng);
    state.qdd(i) = acceleration(rng);
  }
  return state;
}

}  // namespace idlearn::testing
