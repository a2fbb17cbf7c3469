#pragma once
/// @file
/// A serial chain of rigid links moved by revolute or prismatic joints: kinematics, limits and inertial
/// parameters, as plain data (no Simbody, no URDF). Robots read from URDF (plants/) and the rigid-body
/// parameter fit (solvers/) meet here.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace idlearn {

/// Inertial parameters of one rigid link.
struct LinkInertia {
  double mass_kg = 0.0;                                   ///< > 0 for a moving link
  Eigen::Vector3d com_m = Eigen::Vector3d::Zero();        ///< centre of mass in the link frame [m]
  Eigen::Matrix3d inertia_com = Eigen::Matrix3d::Zero();  ///< about the COM, link-frame axes [kg m^2]
};

/// How a joint moves its child link.
enum class ChainJointType {
  kRevolute,   ///< rotation about `axis` by q [rad]
  kPrismatic,  ///< translation along `axis` by q [m]
};

/// One joint of a serial chain and the link it moves. At q = 0 the child link frame is the joint frame:
/// origin `origin_m` and orientation `rotation` in the parent link frame; q moves it about/along `axis`
/// (a unit vector in the joint frame).
struct ChainJoint {
  std::string name;       ///< the joint's name (URDF joint name)
  std::string link_name;  ///< the child link's name
  ChainJointType type = ChainJointType::kRevolute;
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double position_lower = 0.0;  ///< rad or m
  double position_upper = 0.0;  ///< rad or m
  double velocity_limit = 0.0;  ///< rad/s or m/s (0: none given)
  double effort_limit = 0.0;    ///< N m or N (0: none given)
  double damping = 0.0;         ///< viscous coefficient from the URDF, N m s/rad or N s/m
  double friction = 0.0;        ///< Coulomb level from the URDF, N m or N
  LinkInertia link;             ///< the child link (fixed children already merged into it)
};

/// A robot: base (fixed to the world) -> joints[0] -> link 1 -> joints[1] -> ... Gravity in the base frame.
struct RigidBodyChain {
  std::string name;
  std::vector<ChainJoint> joints;
  Eigen::Vector3d gravity_m_per_s2 = Eigen::Vector3d(0.0, 0.0, -9.81);

  int num_joints() const { return static_cast<int>(joints.size()); }
};

}  // namespace idlearn
