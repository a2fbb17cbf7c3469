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
#include <random>
#include <stdexcept>

#include "blocks/constant_source.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "plants/chain_inverse_dynamics_model.h"
#include "plants/kuka_lwr4_model.h"
#include "solvers/ode_integrator.h"
#include "tests/allocation_counter.h"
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

// The plant's derivatives (tree dynamics from q and u, no Simbody realization) against Simbody's own forward
// dynamics (realize(Acceleration), the articulated-body method) at random states, with the KUKA friction, before
// and after a payload is attached.
TEST(ChainPlantTest, TreeDynamicsAgreeWithSimbodyForwardDynamicsAtRandomStates) {
  const RigidBodyChain chain = KukaLwr4Chain();
  ChainPlant::Params params;
  params.friction = KukaLwr4JointFriction();
  params.payload = ChainPlant::Payload{1.5, Eigen::Vector3d(0.02, -0.01, 0.08), 0.5};
  const ChainPlant plant(chain, params);
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  double max_error = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    Eigen::VectorXd q(7), u(7), tau(7);
    for (int i = 0; i < 7; ++i) {
      q[i] = 2.5 * uniform(rng);
      u[i] = (trial % 2 == 0 ? 0.03 : 2.0) * uniform(rng);  // inside and outside the stiction band
      tau[i] = 20.0 * uniform(rng) / (1 + i);
    }
    for (const double time_sec : {0.0, 0.7}) {
      const Eigen::VectorXd fast = plant.CalcAcceleration(q, u, tau, time_sec);
      const Eigen::VectorXd reference = plant.CalcReferenceAcceleration(q, u, tau, time_sec);
      const double error = (fast - reference).cwiseAbs().maxCoeff() / (1.0 + reference.cwiseAbs().maxCoeff());
      max_error = std::max(max_error, error);
    }
  }
  EXPECT_LT(max_error, 1e-11);
  std::cout << "[ measured ] tree dynamics vs realize(Acceleration): max relative difference " << max_error << "\n";
}

TEST(ChainPlantTest, DerivativesWithFrictionAndPayloadDoNotAllocate) {
  const RigidBodyChain chain = KukaLwr4Chain();
  ChainPlant::Params params;
  params.friction = KukaLwr4JointFriction();
  params.payload = ChainPlant::Payload{1.0, Eigen::Vector3d(0.0, 0.0, 0.05), 0.5};
  Eigen::VectorXd tau(7);
  tau << 5, -3, 2, 1, -0.5, 0.3, 0.1;
  Rig rig(chain, params, tau);
  const std::unique_ptr<Context> context = rig.diagram->CreateContext();
  rig.plant->SetState(*context, BentPose(), Eigen::VectorXd::Constant(7, 0.01));
  rig.diagram->EvaluateOutputs(*context);
  Eigen::VectorXd xdot(14);
  const BlockContext plant_context = context->block_context(rig.plant->index());
  {
    testing::ScopedAllocationCounter counter;
    for (const double time_sec : {0.0, 0.6}) {
      context->SetTick(static_cast<std::int64_t>(time_sec * 1000.0), time_sec);
      rig.plant->CalcTimeDerivatives(plant_context, VectorView(xdot.data(), 14));
    }
    EXPECT_EQ(counter.count(), 0);
  }
  EXPECT_TRUE(xdot.allFinite());
}

/// Torque of the trajectory test at time t: holds the bent pose against gravity plus a slow sinusoid per joint,
/// so the joints start at rest (in the stiction band), move and reverse.
Eigen::VectorXd TrajectoryTorque(const Eigen::VectorXd& hold, double t) {
  Eigen::VectorXd tau = hold;
  for (int i = 0; i < 7; ++i) tau[i] += (4.0 / (1 + i)) * std::sin(2.0 * M_PI * (1.0 + 0.3 * i) * t);
  return tau;
}

/// Output "value": TrajectoryTorque at the tick's time (held over the tick).
class TrajectoryTorqueSource final : public Block {
 public:
  explicit TrajectoryTorqueSource(const Eigen::VectorXd& hold) {
    DeclareOutputPort(
        "value", 7,
        [hold](const BlockContext& context, VectorView out) { out = TrajectoryTorque(hold, context.time_sec()); },
        DependsOn::Nothing());
  }
};

// 1 s of the arm with friction at 1 kHz (tree dynamics) under the default integrator (Dormand-Prince, tolerances
// 1e-8) and under tolerances 1e-7 (suggested for the KUKA study), against an independent reference: Simbody's
// realize(Acceleration) with the same friction, integrated tick by tick with tolerances 1e-10.
TEST(ChainPlantTest, OneSecondWithFrictionMatchesATightToleranceSimbodyReference) {
  const RigidBodyChain chain = KukaLwr4Chain();
  ChainPlant::Params params;
  params.friction = KukaLwr4JointFriction();
  const Eigen::VectorXd hold = ChainInverseDynamicsModel(chain).CalcGravityTorque(BentPose());
  DiagramBuilder builder;
  auto& source = builder.Add<TrajectoryTorqueSource>("tau", hold);
  auto& plant = builder.Add<ChainPlant>("arm", chain, params);
  builder.Connect(source.output("value"), plant.tau_input());
  const Diagram diagram = builder.Build();
  SimulatorOptions options;
  options.tick_period_sec = 1e-3;
  Simulator simulator(diagram, options);
  options.integrator.relative_tolerance = 1e-7;
  options.integrator.absolute_tolerance = 1e-7;
  Simulator looser(diagram, options);
  for (Simulator* s : {&simulator, &looser}) {
    plant.SetState(s->context(), BentPose(), Eigen::VectorXd::Zero(7));
    s->Initialize();
  }

  Eigen::VectorXd tau(7);
  const OdeRightHandSide reference_rhs = [&](double, const double* x, double* xdot) {
    const Eigen::Map<const Eigen::VectorXd> q(x, 7), u(x + 7, 7);
    const Eigen::VectorXd udot = plant.CalcReferenceAcceleration(q, u, tau);
    for (int i = 0; i < 7; ++i) {
      xdot[i] = x[7 + i];
      xdot[7 + i] = udot[i];
    }
    return true;
  };
  IntegratorSettings tight;
  tight.relative_tolerance = 1e-10;
  tight.absolute_tolerance = 1e-10;
  const std::unique_ptr<OdeIntegrator> reference = MakeOdeIntegrator(14, reference_rhs, tight);
  Eigen::VectorXd x(14);
  x << BentPose(), Eigen::VectorXd::Zero(7);

  double max_q_error = 0.0, max_q_error_looser = 0.0, max_speed = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const double t = k * 1e-3;
    tau = TrajectoryTorque(hold, t);
    reference->Reset(t, x.data());
    reference->IntegrateTo(t + 1e-3, x.data());
    simulator.Step();
    looser.Step();
    const Eigen::VectorXd q = plant.GetPositions(simulator.context());
    max_q_error = std::max(max_q_error, (q - x.head(7)).cwiseAbs().maxCoeff());
    const Eigen::VectorXd q_looser = plant.GetPositions(looser.context());
    max_q_error_looser = std::max(max_q_error_looser, (q_looser - x.head(7)).cwiseAbs().maxCoeff());
    max_speed = std::max(max_speed, x.tail(7).cwiseAbs().maxCoeff());
  }
  EXPECT_GT(max_speed, 0.3) << "the arm should move";
  EXPECT_LT(max_q_error, 1e-8);
  EXPECT_LT(max_q_error_looser, 1e-7);
  std::cout << "[ measured ] 1 s with friction vs tight Simbody reference: max position difference " << max_q_error
            << " rad (tolerances 1e-8), " << max_q_error_looser << " rad (1e-7)\n";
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
