#pragma once
/// @file
/// Test-only reference kinematics of a RigidBodyChain, written from the chain's definition alone (no
/// Simbody): link poses, COM Jacobians, kinetic and potential energy. The independent reference of the
/// chain plant and inverse-dynamics tests.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

#include "solvers/rigid_body_chain.h"

namespace idlearn::testing {

/// Poses (base frame) of every link at q, and the joint axes and positions in the base frame.
struct ChainPoses {
  std::vector<Eigen::Matrix3d> rotation;  ///< link k frame orientation
  std::vector<Eigen::Vector3d> origin;    ///< link k frame origin (= joint k position)
  std::vector<Eigen::Vector3d> axis;      ///< joint k axis
};

inline ChainPoses CalcChainPoses(const RigidBodyChain& chain, const Eigen::VectorXd& q) {
  ChainPoses poses;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  for (int k = 0; k < chain.num_joints(); ++k) {
    const ChainJoint& joint = chain.joints[k];
    origin += rotation * joint.origin_m;
    rotation = rotation * joint.rotation;
    poses.axis.push_back(rotation * joint.axis);
    if (joint.type == ChainJointType::kRevolute) {
      rotation = rotation * Eigen::AngleAxisd(q[k], joint.axis).toRotationMatrix();
    } else {
      origin += q[k] * poses.axis.back();
    }
    poses.rotation.push_back(rotation);
    poses.origin.push_back(origin);
  }
  return poses;
}

/// Linear (3 x n) and angular (3 x n) Jacobian of point `point` (base frame) fixed to link `link`.
inline void CalcPointJacobian(const RigidBodyChain& chain, const ChainPoses& poses, int link,
                              const Eigen::Vector3d& point, Eigen::MatrixXd& linear, Eigen::MatrixXd& angular) {
  const int n = chain.num_joints();
  linear = Eigen::MatrixXd::Zero(3, n);
  angular = Eigen::MatrixXd::Zero(3, n);
  for (int i = 0; i <= link; ++i) {
    if (chain.joints[i].type == ChainJointType::kRevolute) {
      angular.col(i) = poses.axis[i];
      linear.col(i) = poses.axis[i].cross(point - poses.origin[i]);
    } else {
      linear.col(i) = poses.axis[i];
    }
  }
}

/// Mass matrix sum_k m_k Jv^T Jv + Jw^T R I R^T Jw (about each COM).
inline Eigen::MatrixXd CalcReferenceMassMatrix(const RigidBodyChain& chain, const Eigen::VectorXd& q) {
  const ChainPoses poses = CalcChainPoses(chain, q);
  const int n = chain.num_joints();
  Eigen::MatrixXd mass_matrix = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd linear, angular;
  for (int k = 0; k < n; ++k) {
    const LinkInertia& link = chain.joints[k].link;
    const Eigen::Vector3d com = poses.origin[k] + poses.rotation[k] * link.com_m;
    CalcPointJacobian(chain, poses, k, com, linear, angular);
    const Eigen::Matrix3d inertia = poses.rotation[k] * link.inertia_com * poses.rotation[k].transpose();
    mass_matrix += link.mass_kg * linear.transpose() * linear + angular.transpose() * inertia * angular;
  }
  return mass_matrix;
}

/// Kinetic energy 0.5 qdot^T M(q) qdot [J].
inline double CalcKineticEnergy(const RigidBodyChain& chain, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
  return 0.5 * qdot.dot(CalcReferenceMassMatrix(chain, q) * qdot);
}

/// Potential energy -sum_k m_k g . com_k [J] (zero at the base origin).
inline double CalcPotentialEnergy(const RigidBodyChain& chain, const Eigen::VectorXd& q) {
  const ChainPoses poses = CalcChainPoses(chain, q);
  double energy = 0.0;
  for (int k = 0; k < chain.num_joints(); ++k) {
    const LinkInertia& link = chain.joints[k].link;
    energy -= link.mass_kg * chain.gravity_m_per_s2.dot(poses.origin[k] + poses.rotation[k] * link.com_m);
  }
  return energy;
}

}  // namespace idlearn::testing
