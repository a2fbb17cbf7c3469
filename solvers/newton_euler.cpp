#include "solvers/newton_euler.h"

#include <Eigen/Geometry>
#include <stdexcept>
#include <string>

namespace idlearn {
namespace {

void CheckSizes(const RigidBodyChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                const Eigen::Ref<const Eigen::VectorXd>& qdot, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                const char* caller) {
  const Eigen::Index n = chain.num_joints();
  if (q.size() != n || qdot.size() != n || qdd.size() != n) {
    throw std::invalid_argument(std::string(caller) + ": q, qdot, qdd must have one entry per joint (" +
                                std::to_string(n) + "), got " + std::to_string(q.size()) + ", " +
                                std::to_string(qdot.size()) + ", " + std::to_string(qdd.size()));
  }
}

}  // namespace

void PropagateLinkMotion(const RigidBodyChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                         const Eigen::Ref<const Eigen::VectorXd>& qdot, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                         std::vector<LinkMotion>& motion, const char* caller) {
  CheckSizes(chain, q, qdot, qdd, caller);
  motion.resize(chain.joints.size());
  Eigen::Vector3d parent_angular_velocity = Eigen::Vector3d::Zero();
  Eigen::Vector3d parent_angular_acceleration = Eigen::Vector3d::Zero();
  Eigen::Vector3d parent_origin_acceleration = -chain.gravity_m_per_s2;
  for (int i = 0; i < chain.num_joints(); ++i) {
    const ChainJoint& joint = chain.joints[i];
    LinkMotion& link = motion[i];
    link.axis = joint.axis;
    link.revolute = joint.type == ChainJointType::kRevolute;
    if (link.revolute) {
      link.rotation_in_parent = joint.rotation * Eigen::AngleAxisd(q(i), joint.axis).toRotationMatrix();
      link.origin_in_parent = joint.origin_m;
    } else {
      link.rotation_in_parent = joint.rotation;
      link.origin_in_parent = joint.origin_m + joint.rotation * (joint.axis * q(i));
    }
    const Eigen::Matrix3d to_link = link.rotation_in_parent.transpose();
    const Eigen::Vector3d& p = link.origin_in_parent;
    const Eigen::Vector3d carried_angular_velocity = to_link * parent_angular_velocity;
    link.angular_velocity = carried_angular_velocity;
    link.angular_acceleration = to_link * parent_angular_acceleration;
    link.origin_acceleration = to_link * (parent_origin_acceleration + parent_angular_acceleration.cross(p) +
                                          parent_angular_velocity.cross(parent_angular_velocity.cross(p)));
    if (link.revolute) {
      link.angular_velocity += link.axis * qdot(i);
      link.angular_acceleration += link.axis * qdd(i) + carried_angular_velocity.cross(link.axis * qdot(i));
    } else {
      link.origin_acceleration += 2.0 * carried_angular_velocity.cross(link.axis * qdot(i)) + link.axis * qdd(i);
    }
    parent_angular_velocity = link.angular_velocity;
    parent_angular_acceleration = link.angular_acceleration;
    parent_origin_acceleration = link.origin_acceleration;
  }
}

void CalcNewtonEulerTorque(const RigidBodyChain& chain, const Eigen::Ref<const Eigen::VectorXd>& q,
                           const Eigen::Ref<const Eigen::VectorXd>& qdot, const Eigen::Ref<const Eigen::VectorXd>& qdd,
                           std::vector<LinkMotion>& motion, Eigen::Ref<Eigen::VectorXd> tau, const char* caller) {
  if (tau.size() != chain.num_joints()) {
    throw std::invalid_argument(std::string(caller) + ": tau must have one entry per joint (" +
                                std::to_string(chain.num_joints()) + "), got " + std::to_string(tau.size()));
  }
  const int n = chain.num_joints();
  PropagateLinkMotion(chain, q, qdot, qdd, motion, caller);
  // Backward pass: the wrench (force, moment about the link origin) that link i's parent exerts on link i.
  Eigen::Vector3d child_force = Eigen::Vector3d::Zero();   // in the child's frame
  Eigen::Vector3d child_moment = Eigen::Vector3d::Zero();  // about the child's origin, child's frame
  for (int i = n - 1; i >= 0; --i) {
    const LinkMotion& link = motion[i];
    const LinkInertia& inertia = chain.joints[i].link;
    const Eigen::Vector3d& w = link.angular_velocity;
    const Eigen::Vector3d& alpha = link.angular_acceleration;
    const Eigen::Vector3d& c = inertia.com_m;
    const Eigen::Vector3d com_acceleration = link.origin_acceleration + alpha.cross(c) + w.cross(w.cross(c));
    const Eigen::Vector3d newton_force = inertia.mass_kg * com_acceleration;
    const Eigen::Vector3d euler_moment = inertia.inertia_com * alpha + w.cross(inertia.inertia_com * w);
    Eigen::Vector3d force = newton_force;
    Eigen::Vector3d moment = euler_moment + c.cross(newton_force);
    if (i + 1 < n) {
      const LinkMotion& child = motion[i + 1];
      const Eigen::Vector3d child_force_here = child.rotation_in_parent * child_force;
      force += child_force_here;
      moment += child.rotation_in_parent * child_moment + child.origin_in_parent.cross(child_force_here);
    }
    tau(i) = link.revolute ? link.axis.dot(moment) : link.axis.dot(force);
    child_force = force;
    child_moment = moment;
  }
}

}  // namespace idlearn
