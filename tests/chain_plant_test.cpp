// ChainPlant: the KUKA arm as a Simbody plant (energy, friction, payload), against the reference
// kinematics of tests/chain_kinematics_reference.h (no Simbody).
#include "plants/chain_plant.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "blocks/constant_source.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "plants/chain_inverse_dynamics_model.h"
#include "plants/kuka_lwr4_model.h"
#include "tests/chain_kinematics_reference.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

using testing::CalcKineticEnergy;
using testing::CalcPotentialEnergy;

Eigen::VectorXd BentPose() {
  Eigen::VectorXd q(7);
  q << 0.3, -0.7, 1.1, 1.4, -0.5, 0.9, 2.0;
  return q;
}

/// A ChainPlant driven by a constant torque.
struct Rig {
  Rig(const RigidBodyChain& chain, const ChainPlant::Params& params, const Eigen::VectorXd& tau) {
    DiagramBuilder builder;
    auto& source = builder.Add<ConstantSource>("tau", tau);
    plant = &builder.Add<ChainPlant>("arm", chain, params);
    builder.Connect(source.output("value"), plant->tau_input());
    diagram = std::make_unique<Diagram>(builder.Build());
  }
  /// udot of the plant in `context` at time `time_sec` via the block's time derivatives.
  Eigen::VectorXd Acceleration(Context& context, double time_sec) const {
    context.SetTick(static_cast<std::int64_t>(std::llround(time_sec * 1000.0)), time_sec);
    diagram->EvaluateOutputs(context);
    Eigen::VectorXd xdot(14);
    plant->CalcTimeDerivatives(context.block_context(plant->index()), VectorView(xdot.data(), 14));
    return xdot.tail(7);
  }
  ChainPlant* plant = nullptr;
  std::unique_ptr<Diagram> diagram;
};

TEST(ChainPlantTest, FrictionlessTorqueFreeArmConservesEnergy) {
  const RigidBodyChain chain = KukaLwr4Chain();
  Rig rig(chain, ChainPlant::Params{}, Eigen::VectorXd::Zero(7));
  SimulatorOptions options;
  options.tick_period_sec = 0.01;
  Simulator simulator(*rig.diagram, options);
  Eigen::VectorXd qdot0(7);
  qdot0 << 0.5, -0.4, 0.8, 0.3, -0.6, 1.0, -1.2;
  rig.plant->SetState(simulator.context(), BentPose(), qdot0);
  simulator.Initialize();
  const double energy0 = CalcKineticEnergy(chain, BentPose(), qdot0) + CalcPotentialEnergy(chain, BentPose());
  double max_drift = 0.0;
  for (int k = 0; k < 300; ++k) {  // 3 s
    simulator.Step();
    const Eigen::VectorXd q = rig.plant->GetPositions(simulator.context());
    const Eigen::VectorXd qdot = rig.plant->GetVelocities(simulator.context());
    max_drift =
        std::max(max_drift, std::abs(CalcKineticEnergy(chain, q, qdot) + CalcPotentialEnergy(chain, q) - energy0));
  }
  const Eigen::VectorXd q_end = rig.plant->GetPositions(simulator.context());
  EXPECT_GT((q_end - BentPose()).norm(), 0.5) << "the arm should have moved (falling under gravity)";
  EXPECT_LT(max_drift, 1e-5) << "energy " << energy0 << " J drifted by " << max_drift << " J over 3 s";
  std::cout << "[ measured ] energy drift over 3 s: " << max_drift << " J of " << energy0 << " J\n";
}

TEST(ChainPlantTest, AccelerationAgreesWithSimbodyAndTheReferenceMassMatrix) {
  const RigidBodyChain chain = KukaLwr4Chain();
  const ChainPlant plant(chain);
  Eigen::VectorXd u(7), tau(7);
  u << 0.2, -0.1, 0.4, 0.3, -0.5, 0.6, 0.7;
  tau << 5, -3, 2, 1, -0.5, 0.3, 0.1;
  const Eigen::VectorXd udot = plant.CalcAcceleration(BentPose(), u, tau);
  EXPECT_LT((udot - plant.CalcReferenceAcceleration(BentPose(), u, tau)).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(
      (plant.CalcMassMatrix(BentPose()) - testing::CalcReferenceMassMatrix(chain, BentPose())).cwiseAbs().maxCoeff(),
      1e-12);
}

TEST(ChainPlantTest, FrictionIsSubtractedFromTheTorque) {
  const RigidBodyChain chain = KukaLwr4Chain();
  ChainPlant::Params params;
  params.friction = KukaLwr4JointFriction();
  const ChainPlant with_friction(chain, params);
  const ChainPlant frictionless(chain);
  Eigen::VectorXd u(7), tau(7), f(7);
  u << 0.2, -0.1, 0.04, 0.3, -0.5, 0.01, 0.7;
  tau << 5, -3, 2, 1, -0.5, 0.3, 0.1;
  JointFriction(params.friction).Calc(u, f);
  EXPECT_GT(f.cwiseAbs().minCoeff(), 0.0);
  EXPECT_LT((with_friction.CalcAcceleration(BentPose(), u, tau) - frictionless.CalcAcceleration(BentPose(), u, tau - f))
                .cwiseAbs()
                .maxCoeff(),
            1e-12);
}

TEST(ChainPlantTest, PayloadChangesThePlantAtItsAttachTime) {
  const RigidBodyChain chain = KukaLwr4Chain();
  ChainPlant::Params params;
  params.payload = ChainPlant::Payload{2.0, Eigen::Vector3d(0.0, 0.05, 0.1), 0.5};
  // The reference: the same arm with the point mass merged into link 7 by hand (same COM sum, Steiner).
  RigidBodyChain loaded = chain;
  LinkInertia& flange = loaded.joints.back().link;
  const double m1 = flange.mass_kg, m2 = params.payload->mass_kg;
  const Eigen::Vector3d c1 = flange.com_m, c2 = params.payload->com_m, c = (m1 * c1 + m2 * c2) / (m1 + m2);
  const auto steiner = [&c](double m, const Eigen::Vector3d& p) {
    return Eigen::Matrix3d(m * ((p - c).squaredNorm() * Eigen::Matrix3d::Identity() - (p - c) * (p - c).transpose()));
  };
  flange.inertia_com += steiner(m1, c1) + steiner(m2, c2);
  flange.mass_kg = m1 + m2;
  flange.com_m = c;

  Eigen::VectorXd tau(7), u(7);
  tau << 3, -20, 2, 8, -0.5, 0.3, 0.1;
  u << 0.2, -0.1, 0.4, 0.3, -0.5, 0.6, 0.7;
  Rig rig(chain, params, tau);
  ASSERT_EQ(rig.plant->model_switch_time_sec(), 0.5);
  const std::unique_ptr<Context> context = rig.diagram->CreateContext();
  rig.plant->SetState(*context, BentPose(), u);
  const Eigen::VectorXd before = rig.Acceleration(*context, 0.499);
  const Eigen::VectorXd after = rig.Acceleration(*context, 0.5);
  EXPECT_LT((before - ChainPlant(chain).CalcAcceleration(BentPose(), u, tau)).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((after - ChainPlant(loaded).CalcAcceleration(BentPose(), u, tau)).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_GT((after - before).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_LT((rig.plant->CalcAcceleration(BentPose(), u, tau, 0.6) - after).cwiseAbs().maxCoeff(), 1e-12);

  // Hold torques: the difference is the payload's weight moment J_p^T (-m g), and each holds its plant still.
  const Eigen::VectorXd hold = ChainInverseDynamicsModel(chain).CalcGravityTorque(BentPose());
  const Eigen::VectorXd hold_loaded = ChainInverseDynamicsModel(loaded).CalcGravityTorque(BentPose());
  const testing::ChainPoses poses = testing::CalcChainPoses(chain, BentPose());
  Eigen::MatrixXd linear, angular;
  const Eigen::Vector3d payload_point = poses.origin[6] + poses.rotation[6] * c2;
  testing::CalcPointJacobian(chain, poses, 6, payload_point, linear, angular);
  const Eigen::VectorXd weight_moment = linear.transpose() * (-m2 * chain.gravity_m_per_s2);
  EXPECT_LT((hold_loaded - hold - weight_moment).cwiseAbs().maxCoeff(), 1e-10);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(7);
  EXPECT_LT(rig.plant->CalcAcceleration(BentPose(), zero, hold, 0.0).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT(rig.plant->CalcAcceleration(BentPose(), zero, hold_loaded, 1.0).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_GT(rig.plant->CalcAcceleration(BentPose(), zero, hold, 1.0).cwiseAbs().maxCoeff(), 0.1);
}

TEST(ChainPlantTest, RefusesInvalidParams) {
  const RigidBodyChain chain = KukaLwr4Chain();
  ChainPlant::Params params;
  params.friction.resize(3);
  EXPECT_THROWS_MESSAGE(ChainPlant(chain, params), std::invalid_argument, "friction", "3");
  params.friction.clear();
  params.payload = ChainPlant::Payload{0.0, Eigen::Vector3d::Zero(), 1.0};
  EXPECT_THROWS_MESSAGE(ChainPlant(chain, params), std::invalid_argument, "payload.mass_kg", "> 0");
  RigidBodyChain bad = chain;
  bad.joints[2].link.mass_kg = -1.0;
  EXPECT_THROWS_MESSAGE(ChainPlant{bad}, std::invalid_argument, "ChainPlant", "lwr_joint_3", "mass");
}

}  // namespace
}  // namespace idlearn
