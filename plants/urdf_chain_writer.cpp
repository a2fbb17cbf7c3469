#include "plants/urdf_chain_writer.h"

#include <Eigen/Core>
#include <Eigen/LU>
#include <array>
#include <charconv>
#include <cmath>
#include <stdexcept>
#include <string>
#include <system_error>

namespace idlearn {
namespace {

/// The shortest decimal text that reads back to exactly `value` (finite).
std::string Number(double value) {
  if (value == 0.0) return "0";  // also -0
  std::array<char, 32> buffer{};
  const std::to_chars_result result = std::to_chars(buffer.data(), buffer.data() + buffer.size(), value);
  if (result.ec != std::errc()) throw std::logic_error("WriteUrdfChain: cannot format a number");
  return std::string(buffer.data(), result.ptr);
}

std::string Triple(const Eigen::Vector3d& v) { return Number(v.x()) + " " + Number(v.y()) + " " + Number(v.z()); }

std::string Escaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&apos;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

/// (roll, pitch, yaw) with rotation = Rz(yaw) Ry(pitch) Rx(roll).
Eigen::Vector3d RollPitchYaw(const Eigen::Matrix3d& r) {
  const double pitch = std::atan2(-r(2, 0), std::hypot(r(0, 0), r(1, 0)));
  if (std::hypot(r(0, 0), r(1, 0)) < 1e-12) {  // gimbal lock: only yaw - roll (or yaw + roll) is defined
    return Eigen::Vector3d(0.0, pitch, std::atan2(-r(0, 1), r(1, 1)));
  }
  return Eigen::Vector3d(std::atan2(r(2, 1), r(2, 2)), pitch, std::atan2(r(1, 0), r(0, 0)));
}

[[noreturn]] void Fail(const ChainJoint& joint, const std::string& what) {
  throw std::invalid_argument("WriteUrdfChain: joint '" + joint.name + "': " + what);
}

void CheckJoint(const ChainJoint& joint) {
  const LinkInertia& link = joint.link;
  if (!joint.origin_m.allFinite() || !joint.rotation.allFinite() || !joint.axis.allFinite()) {
    Fail(joint, "origin, rotation or axis is not finite");
  }
  if (!std::isfinite(joint.velocity_limit) || !std::isfinite(joint.effort_limit) || !std::isfinite(joint.damping) ||
      !std::isfinite(joint.friction)) {
    Fail(joint, "a velocity, effort, damping or friction value is not finite");
  }
  const bool continuous = joint.position_lower == -INFINITY && joint.position_upper == INFINITY;
  if (!continuous && (!std::isfinite(joint.position_lower) || !std::isfinite(joint.position_upper))) {
    Fail(joint, "position limits must both be finite, or -inf and +inf (a continuous joint)");
  }
  if (continuous && joint.type == ChainJointType::kPrismatic) Fail(joint, "a prismatic joint needs finite limits");
  if ((joint.rotation.transpose() * joint.rotation - Eigen::Matrix3d::Identity()).norm() > 1e-9 ||
      std::abs(joint.rotation.determinant() - 1.0) > 1e-9) {
    Fail(joint, "rotation is not a rotation matrix (orthonormal, determinant 1)");
  }
  if (!std::isfinite(link.mass_kg) || !link.com_m.allFinite() || !link.inertia_com.allFinite()) {
    Fail(joint, "the link's mass, COM or inertia is not finite");
  }
}

}  // namespace

std::string WriteUrdfChain(const RigidBodyChain& chain, const std::string& robot_name) {
  if (chain.joints.empty()) throw std::invalid_argument("WriteUrdfChain: the chain has no joints");
  std::string base = "base_link";
  for (bool clash = true; clash;) {
    clash = false;
    for (const ChainJoint& joint : chain.joints) clash = clash || joint.link_name == base;
    if (clash) base = "_" + base;
  }
  std::string out = "<?xml version=\"1.0\"?>\n<robot name=\"" + Escaped(robot_name) + "\">\n  <link name=\"" +
                    Escaped(base) + "\"/>\n";
  std::string parent = base;
  for (const ChainJoint& joint : chain.joints) {
    CheckJoint(joint);
    const bool continuous = std::isinf(joint.position_lower);
    const char* type =
        joint.type == ChainJointType::kPrismatic ? "prismatic" : (continuous ? "continuous" : "revolute");
    out += "  <joint name=\"" + Escaped(joint.name) + "\" type=\"" + type + "\">\n";
    out += "    <parent link=\"" + Escaped(parent) + "\"/>\n";
    out += "    <child link=\"" + Escaped(joint.link_name) + "\"/>\n";
    out +=
        "    <origin xyz=\"" + Triple(joint.origin_m) + "\" rpy=\"" + Triple(RollPitchYaw(joint.rotation)) + "\"/>\n";
    out += "    <axis xyz=\"" + Triple(joint.axis) + "\"/>\n";
    out += "    <limit";
    if (!continuous) {
      out += " lower=\"" + Number(joint.position_lower) + "\" upper=\"" + Number(joint.position_upper) + "\"";
    }
    out += " velocity=\"" + Number(joint.velocity_limit) + "\" effort=\"" + Number(joint.effort_limit) + "\"/>\n";
    if (joint.damping != 0.0 || joint.friction != 0.0) {
      out += "    <dynamics damping=\"" + Number(joint.damping) + "\" friction=\"" + Number(joint.friction) + "\"/>\n";
    }
    out += "  </joint>\n";
    const LinkInertia& link = joint.link;
    const Eigen::Matrix3d& i = link.inertia_com;
    out += "  <link name=\"" + Escaped(joint.link_name) + "\">\n    <inertial>\n";
    out += "      <origin xyz=\"" + Triple(link.com_m) + "\" rpy=\"0 0 0\"/>\n";
    out += "      <mass value=\"" + Number(link.mass_kg) + "\"/>\n";
    out += "      <inertia ixx=\"" + Number(i(0, 0)) + "\" iyy=\"" + Number(i(1, 1)) + "\" izz=\"" + Number(i(2, 2)) +
           "\" ixy=\"" + Number(i(0, 1)) + "\" ixz=\"" + Number(i(0, 2)) + "\" iyz=\"" + Number(i(1, 2)) + "\"/>\n";
    out += "    </inertial>\n  </link>\n";
    parent = joint.link_name;
  }
  return out + "</robot>\n";
}

}  // namespace idlearn
