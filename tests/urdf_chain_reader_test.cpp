// ReadUrdfChain: serial chains from URDF text, fixed-joint merging, and every URDF it refuses (by name).
#include "plants/urdf_chain_reader.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

constexpr const char* kSource = "test_arm.urdf";

std::string Inertial(const std::string& mass = "2.0",
                     const std::string& inertia = R"(ixx="0.02" iyy="0.03" izz="0.04" ixy="0" ixz="0" iyz="0")",
                     const std::string& origin = R"(xyz="0 0.01 0.1" rpy="0 0 0")") {
  return "<inertial><origin " + origin + "/><mass value=\"" + mass + "\"/><inertia " + inertia + "/></inertial>";
}

std::string Joint(const std::string& name, const std::string& type, const std::string& parent, const std::string& child,
                  const std::string& extra = "", const std::string& origin = R"(xyz="0 0 0.3" rpy="0 0 0")") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent + "\"/><child link=\"" + child +
         "\"/><origin " + origin + "/>" + extra + "</joint>";
}

const std::string kLimit = R"(<limit lower="-2" upper="2.5" velocity="3" effort="50"/>)";

/// base -> j1 (revolute about z) -> link1 -> j2 (joint2_type, `joint2_extra`) -> link2 (`link2_inertial`).
std::string TwoJointUrdf(const std::string& joint2_type = "revolute",
                         const std::string& joint2_extra = "<axis xyz=\"0 1 0\"/>" + kLimit,
                         const std::string& link2_inertial = Inertial()) {
  return "<robot name=\"arm\"><link name=\"base\"/>" +
         Joint("j1", "revolute", "base", "link1",
               "<axis xyz=\"0 0 1\"/>" + kLimit + R"(<dynamics damping="0.5" friction="0.2"/>)") +
         "<link name=\"link1\">" + Inertial() + "</link>" + Joint("j2", joint2_type, "link1", "link2", joint2_extra) +
         "<link name=\"link2\">" + link2_inertial + "</link></robot>";
}

TEST(UrdfChainReaderTest, ReadsJointsLimitsDynamicsAndInertials) {
  const std::string urdf = "<robot name=\"arm\"><link name=\"base\"/>" +
                           Joint("j1", "revolute", "base", "link1",
                                 "<axis xyz=\"0 0 1\"/>" + kLimit + R"(<dynamics damping="0.5" friction="0.2"/>)",
                                 R"(xyz="0.1 0.2 0.3" rpy="0 0 1.5707963267948966")") +
                           "<link name=\"link1\">" +
                           Inertial("2.0", R"(ixx="0.02" iyy="0.03" izz="0.04" ixy="0" ixz="0" iyz="0")",
                                    R"(xyz="0 0.01 0.1" rpy="0 0 1.5707963267948966")") +
                           "</link>" + Joint("j2", "prismatic", "link1", "link2", "<axis xyz=\"1 0 0\"/>" + kLimit) +
                           "<link name=\"link2\">" + Inertial() + "</link></robot>";
  const RigidBodyChain chain = ReadUrdfChain(urdf, kSource);
  EXPECT_EQ(chain.name, "arm");
  ASSERT_EQ(chain.num_joints(), 2);
  const ChainJoint& j1 = chain.joints[0];
  EXPECT_EQ(j1.name, "j1");
  EXPECT_EQ(j1.link_name, "link1");
  EXPECT_EQ(j1.type, ChainJointType::kRevolute);
  EXPECT_TRUE(j1.origin_m.isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  const Eigen::Matrix3d rz90 = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_TRUE(j1.rotation.isApprox(rz90, 1e-12));
  EXPECT_TRUE(j1.axis.isApprox(Eigen::Vector3d::UnitZ()));
  EXPECT_DOUBLE_EQ(j1.position_lower, -2.0);
  EXPECT_DOUBLE_EQ(j1.position_upper, 2.5);
  EXPECT_DOUBLE_EQ(j1.velocity_limit, 3.0);
  EXPECT_DOUBLE_EQ(j1.effort_limit, 50.0);
  EXPECT_DOUBLE_EQ(j1.damping, 0.5);
  EXPECT_DOUBLE_EQ(j1.friction, 0.2);
  EXPECT_DOUBLE_EQ(j1.link.mass_kg, 2.0);
  EXPECT_TRUE(j1.link.com_m.isApprox(Eigen::Vector3d(0, 0.01, 0.1)));
  // The inertial frame is turned 90 deg about z: ixx and iyy swap in the link frame.
  EXPECT_TRUE(j1.link.inertia_com.isApprox(Eigen::Vector3d(0.03, 0.02, 0.04).asDiagonal().toDenseMatrix(), 1e-12));
  EXPECT_EQ(chain.joints[1].type, ChainJointType::kPrismatic);
  EXPECT_DOUBLE_EQ(chain.joints[1].damping, 0.0);  // no <dynamics>
}

TEST(UrdfChainReaderTest, ContinuousJointIsRevoluteWithoutPositionLimits) {
  const RigidBodyChain chain = ReadUrdfChain(TwoJointUrdf("continuous", "<axis xyz=\"0 1 0\"/>"), kSource);
  EXPECT_EQ(chain.joints[1].type, ChainJointType::kRevolute);
  EXPECT_EQ(chain.joints[1].position_lower, -std::numeric_limits<double>::infinity());
  EXPECT_EQ(chain.joints[1].position_upper, std::numeric_limits<double>::infinity());
}

TEST(UrdfChainReaderTest, MergesFixedChildIntoParentAndFoldsItsTransformIntoTheNextJoint) {
  // link1 (2 kg, COM (0, 0.01, 0.1), diag(0.02, 0.03, 0.04)) -> fixed at (0.2, 0, 0), turned 90 deg about z
  // -> bracket (1 kg, COM (0.1, 0, 0) in its frame, diag(0.01, 0.02, 0.03)) -> j2 at (0, 0, 0.3) in bracket.
  const std::string urdf =
      "<robot name=\"arm\"><link name=\"base\"/>" +
      Joint("j1", "revolute", "base", "link1", "<axis xyz=\"0 0 1\"/>" + kLimit) + "<link name=\"link1\">" +
      Inertial() + "</link>" +
      Joint("bolt", "fixed", "link1", "bracket", "", R"(xyz="0.2 0 0" rpy="0 0 1.5707963267948966")") +
      "<link name=\"bracket\">" +
      Inertial("1.0", R"(ixx="0.01" iyy="0.02" izz="0.03" ixy="0" ixz="0" iyz="0")", R"(xyz="0.1 0 0" rpy="0 0 0")") +
      "</link>" + Joint("j2", "revolute", "bracket", "link2", "<axis xyz=\"1 0 0\"/>" + kLimit) +
      "<link name=\"link2\">" + Inertial() + "</link></robot>";
  const RigidBodyChain chain = ReadUrdfChain(urdf, kSource);
  ASSERT_EQ(chain.num_joints(), 2);
  // By hand: the bracket's COM in link1 is (0.2, 0.1, 0); its inertia in link1 axes is diag(0.02, 0.01, 0.03).
  const LinkInertia& merged = chain.joints[0].link;
  EXPECT_DOUBLE_EQ(merged.mass_kg, 3.0);
  const Eigen::Vector3d c1(0, 0.01, 0.1), c2(0.2, 0.1, 0.0);
  const Eigen::Vector3d com = (2.0 * c1 + 1.0 * c2) / 3.0;
  EXPECT_TRUE(merged.com_m.isApprox(com, 1e-12));
  const auto steiner = [&com](double m, const Eigen::Vector3d& c) {
    const Eigen::Vector3d d = c - com;
    return Eigen::Matrix3d(m * (d.dot(d) * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  const Eigen::Matrix3d expected = Eigen::Vector3d(0.02, 0.03, 0.04).asDiagonal().toDenseMatrix() + steiner(2.0, c1) +
                                   Eigen::Vector3d(0.02, 0.01, 0.03).asDiagonal().toDenseMatrix() + steiner(1.0, c2);
  EXPECT_TRUE(merged.inertia_com.isApprox(expected, 1e-12));
  // j2's origin: bracket at (0.2, 0, 0) turned 90 deg, then (0, 0, 0.3) in it.
  EXPECT_TRUE(chain.joints[1].origin_m.isApprox(Eigen::Vector3d(0.2, 0.0, 0.3), 1e-12));
  EXPECT_TRUE(chain.joints[1].rotation.isApprox(
      Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix(), 1e-12));
  EXPECT_TRUE(chain.joints[1].axis.isApprox(Eigen::Vector3d::UnitX()));  // still in the joint frame
}

TEST(UrdfChainReaderTest, RefusesXmlThatDoesNotParse) {
  EXPECT_THROWS_MESSAGE(ReadUrdfChain("<robot name=\"arm\"><link name=\"base\">", kSource), std::invalid_argument,
                        kSource, "not a valid URDF");
}

TEST(UrdfChainReaderTest, RefusesRevoluteJointWithoutLimits) {
  EXPECT_THROWS_MESSAGE(ReadUrdfChain(TwoJointUrdf("revolute", "<axis xyz=\"0 1 0\"/>"), kSource),
                        std::invalid_argument, kSource, "not a valid URDF", "j2");
}

TEST(UrdfChainReaderTest, RefusesBranch) {
  const std::string urdf =
      "<robot name=\"arm\"><link name=\"base\"/>" +
      Joint("j1", "revolute", "base", "link1", "<axis xyz=\"0 0 1\"/>" + kLimit) + "<link name=\"link1\">" +
      Inertial() + "</link>" + Joint("left", "revolute", "link1", "a", "<axis xyz=\"0 1 0\"/>" + kLimit) +
      Joint("right", "revolute", "link1", "b", "<axis xyz=\"0 1 0\"/>" + kLimit) + "<link name=\"a\">" + Inertial() +
      "</link><link name=\"b\">" + Inertial() + "</link></robot>";
  EXPECT_THROWS_MESSAGE(ReadUrdfChain(urdf, kSource), std::invalid_argument, kSource, "link 'link1'", "branch",
                        "'left'", "'right'");
}

TEST(UrdfChainReaderTest, RefusesLoop) {
  // link2 closes the loop back to link1: every link has a parent, so there is no root.
  const std::string urdf = "<robot name=\"arm\">" +
                           Joint("j1", "revolute", "link2", "link1", "<axis xyz=\"0 0 1\"/>" + kLimit) +
                           "<link name=\"link1\">" + Inertial() + "</link>" +
                           Joint("j2", "revolute", "link1", "link2", "<axis xyz=\"0 1 0\"/>" + kLimit) +
                           "<link name=\"link2\">" + Inertial() + "</link></robot>";
  EXPECT_THROWS_MESSAGE(ReadUrdfChain(urdf, kSource), std::invalid_argument, kSource, "kinematic loop");
}

TEST(UrdfChainReaderTest, RefusesFloatingAndPlanarJoints) {
  EXPECT_THROWS_MESSAGE(ReadUrdfChain(TwoJointUrdf("floating", ""), kSource), std::invalid_argument, kSource,
                        "joint 'j2'", "floating");
  EXPECT_THROWS_MESSAGE(ReadUrdfChain(TwoJointUrdf("planar", "<axis xyz=\"0 0 1\"/>"), kSource), std::invalid_argument,
                        kSource, "joint 'j2'", "planar");
}

TEST(UrdfChainReaderTest, RefusesMimicJoint) {
  EXPECT_THROWS_MESSAGE(
      ReadUrdfChain(TwoJointUrdf("revolute", "<axis xyz=\"0 1 0\"/>" + kLimit + "<mimic joint=\"j1\"/>"), kSource),
      std::invalid_argument, kSource, "joint 'j2'", "<mimic>");
}

TEST(UrdfChainReaderTest, RefusesZeroAndNonUnitAxes) {
  EXPECT_THROWS_MESSAGE(ReadUrdfChain(TwoJointUrdf("revolute", "<axis xyz=\"0 0 0\"/>" + kLimit), kSource),
                        std::invalid_argument, kSource, "joint 'j2'", "zero <axis>");
  EXPECT_THROWS_MESSAGE(ReadUrdfChain(TwoJointUrdf("revolute", "<axis xyz=\"0 2 0\"/>" + kLimit), kSource),
                        std::invalid_argument, kSource, "joint 'j2'", "unit vector");
}

TEST(UrdfChainReaderTest, RefusesMovingLinkWithoutInertial) {
  EXPECT_THROWS_MESSAGE(ReadUrdfChain(TwoJointUrdf("revolute", "<axis xyz=\"0 1 0\"/>" + kLimit, ""), kSource),
                        std::invalid_argument, kSource, "link 'link2'", "no <inertial>");
}

TEST(UrdfChainReaderTest, RefusesNonPositiveMass) {
  EXPECT_THROWS_MESSAGE(
      ReadUrdfChain(TwoJointUrdf("revolute", "<axis xyz=\"0 1 0\"/>" + kLimit, Inertial("0")), kSource),
      std::invalid_argument, kSource, "link 'link2'", "mass");
  EXPECT_THROWS_MESSAGE(
      ReadUrdfChain(TwoJointUrdf("revolute", "<axis xyz=\"0 1 0\"/>" + kLimit, Inertial("-1.5")), kSource),
      std::invalid_argument, kSource, "link 'link2'", "mass");
}

TEST(UrdfChainReaderTest, RefusesInertiaThatIsNotPositiveDefinite) {
  const std::string inertia = Inertial("1.0", R"(ixx="0.02" iyy="0.03" izz="0" ixy="0" ixz="0" iyz="0")");
  EXPECT_THROWS_MESSAGE(ReadUrdfChain(TwoJointUrdf("revolute", "<axis xyz=\"0 1 0\"/>" + kLimit, inertia), kSource),
                        std::invalid_argument, kSource, "link 'link2'", "not positive definite");
}

TEST(UrdfChainReaderTest, RefusesInertiaViolatingTheTriangleInequality) {
  const std::string inertia = Inertial("1.0", R"(ixx="0.01" iyy="0.01" izz="0.05" ixy="0" ixz="0" iyz="0")");
  EXPECT_THROWS_MESSAGE(ReadUrdfChain(TwoJointUrdf("revolute", "<axis xyz=\"0 1 0\"/>" + kLimit, inertia), kSource),
                        std::invalid_argument, kSource, "link 'link2'", "triangle inequality");
}

TEST(UrdfChainReaderTest, RefusesChainWithoutMovingJoint) {
  const std::string urdf = "<robot name=\"statue\"><link name=\"base\"/>" + Joint("j", "fixed", "base", "top") +
                           "<link name=\"top\">" + Inertial() + "</link></robot>";
  EXPECT_THROWS_MESSAGE(ReadUrdfChain(urdf, kSource), std::invalid_argument, kSource, "no revolute");
}

TEST(UrdfChainReaderTest, FileVariantNamesAnUnreadablePath) {
  EXPECT_THROWS_MESSAGE(ReadUrdfChainFile("/nonexistent/arm.urdf"), std::invalid_argument, "/nonexistent/arm.urdf",
                        "cannot be read");
}

}  // namespace
}  // namespace idlearn
