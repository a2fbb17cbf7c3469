#include "plants/urdf_chain_writer.h"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "plants/urdf_chain_reader.h"
#include "tests/error_message_assertions.h"
#include "tests/rigid_body_test_chains.h"

namespace idlearn {
namespace {

/// Every field of `actual` equals `expected` to `tolerance` (absolute; names and types exactly).
void ExpectSameChain(const RigidBodyChain& actual, const RigidBodyChain& expected, double tolerance) {
  EXPECT_EQ(actual.name, expected.name);
  EXPECT_TRUE(actual.gravity_m_per_s2.isApprox(expected.gravity_m_per_s2, 0.0));
  ASSERT_EQ(actual.num_joints(), expected.num_joints());
  for (int j = 0; j < expected.num_joints(); ++j) {
    SCOPED_TRACE("joint " + std::to_string(j));
    const ChainJoint& a = actual.joints[j];
    const ChainJoint& e = expected.joints[j];
    EXPECT_EQ(a.name, e.name);
    EXPECT_EQ(a.link_name, e.link_name);
    EXPECT_EQ(a.type, e.type);
    EXPECT_LE((a.origin_m - e.origin_m).cwiseAbs().maxCoeff(), tolerance);
    EXPECT_LE((a.rotation - e.rotation).cwiseAbs().maxCoeff(), tolerance);
    EXPECT_LE((a.axis - e.axis).cwiseAbs().maxCoeff(), tolerance);
    EXPECT_EQ(a.position_lower, e.position_lower);
    EXPECT_EQ(a.position_upper, e.position_upper);
    EXPECT_EQ(a.velocity_limit, e.velocity_limit);
    EXPECT_EQ(a.effort_limit, e.effort_limit);
    EXPECT_EQ(a.damping, e.damping);
    EXPECT_EQ(a.friction, e.friction);
    EXPECT_EQ(a.link.mass_kg, e.link.mass_kg);
    EXPECT_LE((a.link.com_m - e.link.com_m).cwiseAbs().maxCoeff(), tolerance);
    EXPECT_LE((a.link.inertia_com - e.link.inertia_com).cwiseAbs().maxCoeff(), tolerance);
  }
}

TEST(UrdfChainWriterTest, KukaRoundTripsExactly) {
  const RigidBodyChain kuka = KukaLwr4Chain();
  const std::string urdf = WriteUrdfChain(kuka, kuka.name);
  ExpectSameChain(ReadUrdfChain(urdf, "written"), kuka, 0.0);  // identity rotations: every number exact
  EXPECT_NE(urdf.find("<robot name=\"kuka_lwr4\">"), std::string::npos);
}

TEST(UrdfChainWriterTest, RandomChainWithRotationsRoundTrips) {
  std::mt19937 rng(7);
  RigidBodyChain chain = testing::RandomChain(rng, 6);
  chain.gravity_m_per_s2 = Eigen::Vector3d(0.0, 0.0, -9.81);  // URDF has no gravity: the reader's default
  chain.joints[0].velocity_limit = 1.2345678901234567;
  chain.joints[0].effort_limit = 176.0;
  chain.joints[2].damping = 0.3;
  chain.joints[2].friction = 1e-5;
  chain.joints[3].position_lower = -std::numeric_limits<double>::infinity();  // continuous
  chain.joints[3].position_upper = std::numeric_limits<double>::infinity();
  chain.joints[4].rotation = Eigen::AngleAxisd(1.5707963267948966, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                             Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();  // gimbal lock
  chain.joints[5].link_name = "base_link";  // the base is renamed
  const std::string urdf = WriteUrdfChain(chain, chain.name);
  EXPECT_NE(urdf.find("type=\"continuous\""), std::string::npos);
  EXPECT_NE(urdf.find("<link name=\"_base_link\"/>"), std::string::npos);
  ExpectSameChain(ReadUrdfChain(urdf, "written"), chain, 1e-12);
}

TEST(UrdfChainWriterTest, EscapesNames) {
  RigidBodyChain chain = KukaLwr4Chain();
  chain.joints[0].name = "a<&>\"'b";
  const RigidBodyChain read = ReadUrdfChain(WriteUrdfChain(chain, "r&d"), "written");
  EXPECT_EQ(read.name, "r&d");
  EXPECT_EQ(read.joints[0].name, "a<&>\"'b");
}

TEST(UrdfChainWriterTest, RejectsInvalidChains) {
  EXPECT_THROWS_MESSAGE(WriteUrdfChain(RigidBodyChain{}, "x"), std::invalid_argument, "no joints");
  RigidBodyChain chain = KukaLwr4Chain();
  chain.joints[2].link.mass_kg = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROWS_MESSAGE(WriteUrdfChain(chain, "x"), std::invalid_argument, "lwr_joint_3", "not finite");
  chain = KukaLwr4Chain();
  chain.joints[1].rotation(0, 0) = 2.0;
  EXPECT_THROWS_MESSAGE(WriteUrdfChain(chain, "x"), std::invalid_argument, "lwr_joint_2", "rotation");
  chain = KukaLwr4Chain();
  chain.joints[1].position_upper = std::numeric_limits<double>::infinity();
  EXPECT_THROWS_MESSAGE(WriteUrdfChain(chain, "x"), std::invalid_argument, "lwr_joint_2", "position limits");
}

}  // namespace
}  // namespace idlearn
