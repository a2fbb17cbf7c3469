// The provided KUKA LWR 4+ model: the embedded URDF matches the parameter table (docs/kuka_lwr4_model.md),
// checked against a mass matrix computed here from the table's numbers, independently of URDF and Simbody.
#include "plants/kuka_lwr4_model.h"

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <array>
#include <cmath>

#include "plants/chain_inverse_dynamics_model.h"

namespace idlearn {
namespace {

/// One row of the parameter table (kuka_lwr4_parameters.md), typed in again here.
struct TableRow {
  double origin_z;
  Eigen::Vector3d axis;
  double mass;
  Eigen::Vector3d com;
  double ixx, iyy, izz, iyz;
};

const std::array<TableRow, 7>& Table() {
  static const std::array<TableRow, 7> rows = {{
      {0.102, {0, 0, 1}, 2.3034, {0, 0.02333, 0.11815}, 0.015608, 0.015347, 0.004407, 0.003192},
      {0.2085, {0, -1, 0}, 2.3034, {0, -0.03275, 0.07366}, 0.014235, 0.014132, 0.004248, 0.002281},
      {0.1915, {0, 0, 1}, 2.3034, {0, -0.02333, 0.11815}, 0.015610, 0.015348, 0.004407, -0.003192},
      {0.2085, {0, 1, 0}, 2.3034, {0, 0.03274, 0.07366}, 0.014234, 0.014132, 0.004248, -0.002281},
      {0.1915, {0, 0, 1}, 1.6006, {0, 0.02078, 0.08621}, 0.008808, 0.008135, 0.003597, 0.002614},
      {0.1985, {0, -1, 0}, 1.8, {0, 0.0006, 0.0004}, 0.0049, 0.0047, 0.0036, 0.0},
      {0.078, {0, 0, 1}, 0.3, {0, 0, -0.01581}, 0.001, 0.001, 0.001, 0.0},
  }};
  return rows;
}

/// M(q) = sum_k m_k Jv_k^T Jv_k + Jw_k^T R_k I_k R_k^T Jw_k from the table, by forward kinematics.
Eigen::Matrix<double, 7, 7> TableMassMatrix(const Eigen::Matrix<double, 7, 1>& q) {
  Eigen::Vector3d joint_position[7], joint_axis[7];
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix<double, 7, 7> mass_matrix = Eigen::Matrix<double, 7, 7>::Zero();
  for (int k = 0; k < 7; ++k) {
    const TableRow& row = Table()[k];
    position += rotation * Eigen::Vector3d(0, 0, row.origin_z);
    joint_position[k] = position;
    joint_axis[k] = rotation * row.axis;
    rotation = rotation * Eigen::AngleAxisd(q[k], row.axis).toRotationMatrix();
    const Eigen::Vector3d com = position + rotation * row.com;
    Eigen::Matrix3d inertia;
    inertia << row.ixx, 0, 0, 0, row.iyy, row.iyz, 0, row.iyz, row.izz;
    const Eigen::Matrix3d inertia_world = rotation * inertia * rotation.transpose();
    Eigen::Matrix<double, 3, 7> jv = Eigen::Matrix<double, 3, 7>::Zero(), jw = Eigen::Matrix<double, 3, 7>::Zero();
    for (int i = 0; i <= k; ++i) {
      jw.col(i) = joint_axis[i];
      jv.col(i) = joint_axis[i].cross(com - joint_position[i]);
    }
    mass_matrix += row.mass * jv.transpose() * jv + jw.transpose() * inertia_world * jw;
  }
  return mass_matrix;
}

TEST(KukaLwr4ModelTest, UrdfIsEmbeddedAndReadsAsSevenRevoluteJoints) {
  EXPECT_NE(KukaLwr4Urdf().find("<robot name=\"kuka_lwr4\">"), std::string::npos);
  const RigidBodyChain chain = KukaLwr4Chain();
  EXPECT_EQ(chain.name, "kuka_lwr4");
  ASSERT_EQ(chain.num_joints(), 7);
  double total_mass = 0.0;
  for (int k = 0; k < 7; ++k) {
    const ChainJoint& joint = chain.joints[k];
    EXPECT_EQ(joint.type, ChainJointType::kRevolute);
    EXPECT_TRUE(joint.axis.isApprox(Table()[k].axis)) << joint.name;
    EXPECT_TRUE(joint.origin_m.isApprox(Eigen::Vector3d(0, 0, Table()[k].origin_z))) << joint.name;
    EXPECT_DOUBLE_EQ(joint.link.mass_kg, Table()[k].mass) << joint.name;
    EXPECT_NEAR(joint.position_upper, (k % 2 == 0 ? 170.0 : 120.0) * M_PI / 180.0, 1e-6) << joint.name;
    EXPECT_EQ(joint.damping, 0.0) << "the rigid-body model must not know the friction";
    total_mass += joint.link.mass_kg;
  }
  EXPECT_NEAR(total_mass, 12.9142, 1e-9);  // within the reference 16 kg +-30% (FloBaRoID)
  EXPECT_TRUE(chain.gravity_m_per_s2.isApprox(Eigen::Vector3d(0, 0, -9.81)));
}

TEST(KukaLwr4ModelTest, MassMatrixMatchesTheParameterTableAndIsSymmetricPositiveDefinite) {
  const ChainInverseDynamicsModel model(KukaLwr4Chain());
  Eigen::Matrix<double, 7, 1> q_bent;
  q_bent << 0.3, -0.7, 1.1, 1.4, -0.5, 0.9, 2.0;
  for (const Eigen::Matrix<double, 7, 1>& q : {Eigen::Matrix<double, 7, 1>::Zero().eval(), q_bent}) {
    const Eigen::MatrixXd mass_matrix = model.CalcMassMatrix(q);
    const Eigen::Matrix<double, 7, 7> expected = TableMassMatrix(q);
    EXPECT_LT((mass_matrix - expected).cwiseAbs().maxCoeff(), 1e-12) << "M(q) =\n"
                                                                     << mass_matrix << "\nexpected\n"
                                                                     << expected;
    EXPECT_LT((mass_matrix - mass_matrix.transpose()).cwiseAbs().maxCoeff(), 1e-14);
    EXPECT_EQ(Eigen::LLT<Eigen::MatrixXd>(mass_matrix).info(), Eigen::Success);
  }
}

TEST(KukaLwr4ModelTest, JointFrictionDefaultsFollowTheParameterFile) {
  const std::vector<JointFriction::Params> friction = KukaLwr4JointFriction();
  ASSERT_EQ(friction.size(), 7u);
  EXPECT_DOUBLE_EQ(friction[0].viscous, 0.674);
  EXPECT_DOUBLE_EQ(friction[6].viscous, 0.193);
  for (const JointFriction::Params& p : friction) {
    EXPECT_GE(p.coulomb, 0.04);
    EXPECT_LE(p.coulomb, 1.2);
    EXPECT_NEAR(p.static_friction, 1.6 * p.coulomb, 1e-12);
    EXPECT_DOUBLE_EQ(p.stribeck_velocity, 0.05);
    EXPECT_DOUBLE_EQ(p.smoothing_velocity, 0.02);
  }
  EXPECT_NO_THROW(JointFriction{friction});
}

}  // namespace
}  // namespace idlearn
