#include "plants/urdf_chain_reader.h"

#include <console_bridge/console.h>
#include <urdf_model/model.h>
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <string>

namespace idlearn {
namespace {

/// Collects urdfdom's error messages (console_bridge) while alive, instead of printing them to stderr.
/// console_bridge's handler is process-global, so parses are serialized by a mutex.
class CapturedUrdfMessages final : public console_bridge::OutputHandler {
 public:
  CapturedUrdfMessages() : lock_(Mutex()) { console_bridge::useOutputHandler(this); }
  ~CapturedUrdfMessages() override { console_bridge::restorePreviousOutputHandler(); }
  CapturedUrdfMessages(const CapturedUrdfMessages&) = delete;
  CapturedUrdfMessages& operator=(const CapturedUrdfMessages&) = delete;

  void log(const std::string& text, console_bridge::LogLevel level, const char* /*filename*/, int /*line*/) override {
    if (level < console_bridge::CONSOLE_BRIDGE_LOG_ERROR) return;
    text_ += (text_.empty() ? "" : "; ") + text;
  }
  const std::string& text() const { return text_; }

 private:
  static std::mutex& Mutex() {
    static std::mutex mutex;
    return mutex;
  }
  std::lock_guard<std::mutex> lock_;
  std::string text_;
};

[[noreturn]] void Fail(const std::string& source, const std::string& what) {
  throw std::invalid_argument("URDF '" + source + "': " + what);
}

Eigen::Vector3d ToEigen(const urdf::Vector3& v) { return Eigen::Vector3d(v.x, v.y, v.z); }

/// A rigid transform (rotation R, translation p): x_parent = R x_child + p.
struct Frame {
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();
  Frame Then(const Frame& child) const {
    return Frame{rotation * child.rotation, rotation * child.translation + translation};
  }
};

Frame ToFrame(const urdf::Pose& pose) {
  double x = 0.0, y = 0.0, z = 0.0, w = 1.0;
  pose.rotation.getQuaternion(x, y, z, w);
  return Frame{Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix(), ToEigen(pose.position)};
}

/// Throws unless `inertia` (kg m^2, about the COM) is symmetric positive definite with principal moments
/// satisfying the triangle inequality; `what` names the element.
void CheckInertia(const Eigen::Matrix3d& inertia, const std::string& source, const std::string& what) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(inertia);
  const Eigen::Vector3d moments = solver.eigenvalues();  // ascending
  const double scale = moments.cwiseAbs().maxCoeff();
  if (!inertia.allFinite() || !(moments[0] > 1e-12 * scale) || !(scale > 0.0)) {
    std::ostringstream text;
    text << what << " has an inertia that is not positive definite (principal moments " << moments[0] << ", "
         << moments[1] << ", " << moments[2] << " kg m^2)";
    Fail(source, text.str());
  }
  if (moments[2] > moments[0] + moments[1] + 1e-9 * scale) {
    std::ostringstream text;
    text << what << " has principal moments " << moments[0] << ", " << moments[1] << ", " << moments[2]
         << " kg m^2 that violate the triangle inequality (largest <= sum of the other two)";
    Fail(source, text.str());
  }
}

/// The <inertial> of `link` in the link frame (COM, inertia about the COM in link axes), validated.
LinkInertia ReadInertial(const urdf::Link& link, const std::string& source) {
  const urdf::Inertial& inertial = *link.inertial;
  const std::string what = "link '" + link.name + "' <inertial>";
  if (!(inertial.mass > 0.0) || !std::isfinite(inertial.mass)) {
    Fail(source, what + " has mass " + std::to_string(inertial.mass) + " (needs a finite mass > 0 kg)");
  }
  Eigen::Matrix3d principal_axes_inertia;
  principal_axes_inertia << inertial.ixx, inertial.ixy, inertial.ixz, inertial.ixy, inertial.iyy, inertial.iyz,
      inertial.ixz, inertial.iyz, inertial.izz;
  const Frame origin = ToFrame(inertial.origin);
  LinkInertia result;
  result.mass_kg = inertial.mass;
  result.com_m = origin.translation;
  result.inertia_com = origin.rotation * principal_axes_inertia * origin.rotation.transpose();
  CheckInertia(result.inertia_com, source, what);
  return result;
}

bool IsAllZero(const urdf::Inertial& inertial) {
  return inertial.mass == 0.0 && inertial.ixx == 0.0 && inertial.iyy == 0.0 && inertial.izz == 0.0 &&
         inertial.ixy == 0.0 && inertial.ixz == 0.0 && inertial.iyz == 0.0;
}

/// Adds `child` (given in a frame whose pose in `parent`'s link frame is `child_in_parent`) to `parent`.
void MergeInto(LinkInertia& parent, const LinkInertia& child, const Frame& child_in_parent) {
  const double mass = parent.mass_kg + child.mass_kg;
  const Eigen::Vector3d child_com = child_in_parent.rotation * child.com_m + child_in_parent.translation;
  const Eigen::Vector3d com = (parent.mass_kg * parent.com_m + child.mass_kg * child_com) / mass;
  const auto shifted = [&com](double m, const Eigen::Vector3d& c) {
    const Eigen::Vector3d d = c - com;
    return Eigen::Matrix3d(m * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  const Eigen::Matrix3d child_inertia =
      child_in_parent.rotation * child.inertia_com * child_in_parent.rotation.transpose();
  parent.inertia_com =
      parent.inertia_com + shifted(parent.mass_kg, parent.com_m) + child_inertia + shifted(child.mass_kg, child_com);
  parent.com_m = com;
  parent.mass_kg = mass;
}

const char* TypeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

/// The moving joint `joint` as a ChainJoint (without its link inertia), its origin preceded by `fixed_before`.
ChainJoint ReadMovingJoint(const urdf::Joint& joint, const Frame& fixed_before, const std::string& source) {
  const std::string what = "joint '" + joint.name + "'";
  if (joint.mimic) Fail(source, what + " has a <mimic> element; mimic joints are not supported");
  const Eigen::Vector3d axis = ToEigen(joint.axis);
  if (!axis.allFinite() || axis.norm() == 0.0) Fail(source, what + " has a zero <axis>");
  if (std::abs(axis.norm() - 1.0) > 1e-6) {
    Fail(source, what + " has an <axis> of norm " + std::to_string(axis.norm()) + " (needs a unit vector)");
  }
  const Frame origin = fixed_before.Then(ToFrame(joint.parent_to_joint_origin_transform));
  ChainJoint result;
  result.name = joint.name;
  result.link_name = joint.child_link_name;
  result.type = joint.type == urdf::Joint::PRISMATIC ? ChainJointType::kPrismatic : ChainJointType::kRevolute;
  result.origin_m = origin.translation;
  result.rotation = origin.rotation;
  result.axis = axis;
  if (joint.limits) {
    result.position_lower = joint.limits->lower;
    result.position_upper = joint.limits->upper;
    result.velocity_limit = joint.limits->velocity;
    result.effort_limit = joint.limits->effort;
  }
  if (joint.type == urdf::Joint::CONTINUOUS) {
    result.position_lower = -std::numeric_limits<double>::infinity();
    result.position_upper = std::numeric_limits<double>::infinity();
  }
  if (joint.dynamics) {
    result.damping = joint.dynamics->damping;
    result.friction = joint.dynamics->friction;
  }
  return result;
}

}  // namespace

RigidBodyChain ReadUrdfChain(const std::string& urdf_text, const std::string& source) {
  urdf::ModelInterfaceSharedPtr model;
  {
    CapturedUrdfMessages messages;
    model = urdf::parseURDF(urdf_text);
    if (!model) {
      Fail(source,
           "not a valid URDF (XML that does not parse, a missing element, a kinematic loop or a link with "
           "two parent joints): " +
               (messages.text().empty() ? std::string("urdfdom gave no reason") : messages.text()));
    }
  }
  RigidBodyChain chain;
  chain.name = model->getName();
  urdf::LinkConstSharedPtr link = model->getRoot();
  if (!link) Fail(source, "has no root link");
  Frame fixed_before;             // pose of the current link in the frame of the last moving link (or the root)
  LinkInertia* moving = nullptr;  // the last moving link, which absorbs fixed children
  while (!link->child_joints.empty()) {
    if (link->child_joints.size() > 1) {
      std::string names;
      for (const auto& joint : link->child_joints) names += (names.empty() ? "'" : ", '") + joint->name + "'";
      Fail(source, "link '" + link->name + "' has " + std::to_string(link->child_joints.size()) + " child joints (" +
                       names + "): a branch; only serial chains are supported");
    }
    const urdf::Joint& joint = *link->child_joints.front();
    const urdf::LinkConstSharedPtr child = model->getLink(joint.child_link_name);
    if (!child) Fail(source, "joint '" + joint.name + "' names a missing child link '" + joint.child_link_name + "'");
    switch (joint.type) {
      case urdf::Joint::FIXED: {
        fixed_before = fixed_before.Then(ToFrame(joint.parent_to_joint_origin_transform));
        if (child->inertial && !IsAllZero(*child->inertial)) {
          const LinkInertia inertia = ReadInertial(*child, source);
          if (moving) {
            MergeInto(*moving, inertia, fixed_before);
            CheckInertia(moving->inertia_com, source,
                         "link '" + chain.joints.back().link_name + "' merged with fixed link '" + child->name + "'");
          }
        }
        break;
      }
      case urdf::Joint::REVOLUTE:
      case urdf::Joint::CONTINUOUS:
      case urdf::Joint::PRISMATIC: {
        ChainJoint chain_joint = ReadMovingJoint(joint, fixed_before, source);
        if (!child->inertial) {
          Fail(source, "link '" + child->name + "' (moved by joint '" + joint.name + "') has no <inertial>");
        }
        chain_joint.link = ReadInertial(*child, source);
        chain.joints.push_back(std::move(chain_joint));
        moving = &chain.joints.back().link;
        fixed_before = Frame{};
        break;
      }
      default:
        Fail(source, "joint '" + joint.name + "' is of type " + TypeName(joint.type) +
                         "; only revolute, continuous, prismatic and fixed joints are supported");
    }
    link = child;
  }
  if (chain.joints.empty()) Fail(source, "has no revolute, continuous or prismatic joint");
  return chain;
}

RigidBodyChain ReadUrdfChainFile(const std::string& path) {
  std::ifstream stream(path);
  if (!stream) throw std::invalid_argument("URDF file '" + path + "' cannot be read");
  std::stringstream text;
  text << stream.rdbuf();
  return ReadUrdfChain(text.str(), path);
}

}  // namespace idlearn
