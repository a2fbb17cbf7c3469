#include "plants/planar_point_mass_plant.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <memory>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

constexpr double kMass = 5.0;
// Default friction coefficients, written out here for the closed forms.
constexpr double kViscous = 2.0, kCoulomb = 1.0, kStatic = 1.5, kStribeck = 0.1, kSmoothing = 0.01;

double ReferenceFriction(double v) {
  return kViscous * v +
         (kCoulomb + (kStatic - kCoulomb) * std::exp(-(v / kStribeck) * (v / kStribeck))) * std::tanh(v / kSmoothing);
}

/// Test source: outputs its discrete state "value" (set by the test), reading no input.
class HeldTorque final : public Block {
 public:
  explicit HeldTorque(int size) {
    value_ = DeclareDiscreteState("value", Eigen::VectorXd::Zero(size));
    DeclareOutputPort("tau", size, &HeldTorque::CalcTau, DependsOn::Nothing());
  }
  DiscreteStateIndex value() const { return value_; }

 private:
  void CalcTau(const BlockContext& context, VectorView tau) const { tau = context.discrete_state(value_); }
  DiscreteStateIndex value_;
};

/// Test source: `before` for ticks < `switch_tick`, then `after` (a function of the tick only).
class SwitchedTorque final : public Block {
 public:
  SwitchedTorque(Eigen::VectorXd before, Eigen::VectorXd after, std::int64_t switch_tick)
      : before_(std::move(before)), after_(std::move(after)), switch_tick_(switch_tick) {
    DeclareOutputPort("tau", static_cast<int>(before_.size()), &SwitchedTorque::CalcTau, DependsOn::Nothing());
  }

 private:
  void CalcTau(const BlockContext& context, VectorView tau) const {
    tau = context.tick() < switch_tick_ ? before_ : after_;
  }
  Eigen::VectorXd before_, after_;
  std::int64_t switch_tick_;
};

PlanarPointMassPlant::Params Frictionless(double mass_kg = kMass) {
  PlanarPointMassPlant::Params params;
  params.mass_kg = mass_kg;
  params.enable_friction = false;
  return params;
}

/// A plant fed by a HeldTorque: evaluates the plant's derivatives for given (q, u, tau).
struct DerivativeRig {
  explicit DerivativeRig(const PlanarPointMassPlant::Params& params) {
    DiagramBuilder builder;
    source = &builder.Add<HeldTorque>("torque", 2);
    plant = &builder.Add<PlanarPointMassPlant>("plant", params);
    builder.Connect(source->output("tau"), plant->input("tau"));
    diagram = std::make_unique<Diagram>(builder.Build());
    context = diagram->CreateContext();
  }
  Eigen::Vector4d Derivatives(const Eigen::Vector2d& q, const Eigen::Vector2d& u, const Eigen::Vector2d& tau) {
    plant->SetState(*context, q, u);
    context->SetDiscreteState(*source, source->value(), tau);
    diagram->EvaluateOutputs(*context);
    Eigen::Vector4d xdot;
    plant->CalcTimeDerivatives(context->block_context(plant->index()), VectorView(xdot.data(), 4));
    return xdot;
  }
  HeldTorque* source = nullptr;
  PlanarPointMassPlant* plant = nullptr;
  std::unique_ptr<Diagram> diagram;
  std::unique_ptr<Context> context;
};

TEST(PlanarPointMassPlantTest, FrictionlessAccelerationIsTorqueOverMass) {
  DerivativeRig rig(Frictionless());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> pos(-2.0, 2.0), vel(-1.0, 1.0), force(-20.0, 20.0);
  for (int trial = 0; trial < 50; ++trial) {
    const Eigen::Vector2d q(pos(rng), pos(rng)), u(vel(rng), vel(rng)), tau(force(rng), force(rng));
    const Eigen::Vector4d xdot = rig.Derivatives(q, u, tau);
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(xdot[i], u[i]);
      EXPECT_NEAR(xdot[2 + i], tau[i] / kMass, 1e-13 * (1.0 + std::abs(tau[i] / kMass)));
    }
  }
}

TEST(PlanarPointMassPlantTest, OtherMassScalesTheAcceleration) {
  DerivativeRig rig(Frictionless(2.5));
  const Eigen::Vector4d xdot =
      rig.Derivatives(Eigen::Vector2d(0.3, -0.2), Eigen::Vector2d(0.1, 0.4), Eigen::Vector2d(5.0, -1.0));
  EXPECT_NEAR(xdot[2], 2.0, 1e-13);
  EXPECT_NEAR(xdot[3], -0.4, 1e-13);
}

TEST(PlanarPointMassPlantTest, FrictionSubtractsFromTorque) {
  DerivativeRig rig(PlanarPointMassPlant::Params{});
  ASSERT_NE(rig.plant->friction(), nullptr);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> pos(-2.0, 2.0), vel(-0.8, 0.8), force(-10.0, 10.0);
  std::vector<Eigen::Vector2d> velocities;
  for (int trial = 0; trial < 50; ++trial) velocities.emplace_back(vel(rng), 0.02 * vel(rng));  // incl. |u| < v_eps
  velocities.emplace_back(0.0, 0.0);
  velocities.emplace_back(0.003, -0.07);
  for (const Eigen::Vector2d& u : velocities) {
    const Eigen::Vector2d q(pos(rng), pos(rng)), tau(force(rng), force(rng));
    const Eigen::Vector4d xdot = rig.Derivatives(q, u, tau);
    for (int i = 0; i < 2; ++i) {
      const double expected = (tau[i] - ReferenceFriction(u[i])) / kMass;
      EXPECT_EQ(xdot[i], u[i]);
      EXPECT_NEAR(xdot[2 + i], expected, 1e-13 * (1.0 + std::abs(expected))) << "u = " << u[i];
    }
  }
}

TEST(PlanarPointMassPlantTest, MassMatrixIsFiveIdentity) {
  const PlanarPointMassPlant plant;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> pos(-5.0, 5.0);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::MatrixXd m = plant.CalcMassMatrix(Eigen::Vector2d(pos(rng), pos(rng)));
    ASSERT_EQ(m.rows(), 2);
    ASSERT_EQ(m.cols(), 2);
    EXPECT_NEAR((m - 5.0 * Eigen::Matrix2d::Identity()).cwiseAbs().maxCoeff(), 0.0, 1e-14);
  }
  EXPECT_THROW(plant.CalcMassMatrix(Eigen::Vector3d::Zero()), std::invalid_argument);
}

TEST(PlanarPointMassPlantTest, ParamsAndValidation) {
  const PlanarPointMassPlant plant;
  EXPECT_EQ(plant.params().mass_kg, 5.0);
  EXPECT_TRUE(plant.params().enable_friction);
  EXPECT_EQ(plant.num_mobilities(), 2);
  EXPECT_EQ(plant.continuous_state_size(), 4);
  EXPECT_EQ(PlanarPointMassPlant(Frictionless()).friction(), nullptr);
  for (double bad : {0.0, -1.0, std::nan("")}) {
    EXPECT_THROWS_MESSAGE(PlanarPointMassPlant rejected(Frictionless(bad)), std::invalid_argument, "mass_kg")
        << "mass " << bad;
  }
  PlanarPointMassPlant::Params params;
  params.friction.smoothing_velocity = -0.01;
  EXPECT_THROW(PlanarPointMassPlant rejected(params), std::invalid_argument);
  params.enable_friction = false;  // coefficients of a disabled friction are not used
  EXPECT_NO_THROW(PlanarPointMassPlant accepted(params));
}

/// Runs `source` -> plant under a Simulator with 10 ms ticks from (q0, u0) to `t_final`.
template <class Source, class... SourceArgs>
Eigen::Vector4d Simulate(const PlanarPointMassPlant::Params& params, const Eigen::Vector2d& q0,
                         const Eigen::Vector2d& u0, double t_final, SourceArgs&&... source_args) {
  DiagramBuilder builder;
  auto& source = builder.Add<Source>("torque", std::forward<SourceArgs>(source_args)...);
  auto& plant = builder.Add<PlanarPointMassPlant>("plant", params);
  builder.Connect(source.output("tau"), plant.input("tau"));
  const Diagram diagram = builder.Build();
  SimulatorOptions options;
  options.tick_period_sec = 0.01;
  Simulator simulator(diagram, options);
  plant.SetState(simulator.context(), q0, u0);
  simulator.Initialize();
  simulator.AdvanceTo(t_final);
  EXPECT_NEAR(simulator.context().time_sec(), t_final, 1e-12);
  Eigen::Vector4d x = simulator.context().continuous_state(plant);
  return x;
}

TEST(PlanarPointMassPlantTest, ConstantForceIntegratesToParabola) {
  const Eigen::Vector2d q0(0.4, -1.2), u0(0.5, 0.25), tau(3.0, -7.5);
  const double t = 5.0;
  const Eigen::Vector4d x =
      Simulate<SwitchedTorque>(Frictionless(), q0, u0, t, Eigen::VectorXd(tau), Eigen::VectorXd(tau), std::int64_t{0});
  for (int i = 0; i < 2; ++i) {
    const double a = tau[i] / kMass;
    const double q_expected = q0[i] + u0[i] * t + 0.5 * a * t * t;
    const double u_expected = u0[i] + a * t;
    EXPECT_NEAR(x[i], q_expected, 1e-8 * std::abs(q_expected));
    EXPECT_NEAR(x[2 + i], u_expected, 1e-8 * std::abs(u_expected));
  }
}

TEST(PlanarPointMassPlantTest, PiecewiseConstantForceIntegratesToJoinedParabolas) {
  const Eigen::Vector2d q0(-0.3, 0.8), u0(-0.2, 0.6), tau1(4.0, -2.0), tau2(-6.0, 1.0);
  const std::int64_t switch_tick = 250;  // t = 2.5 s
  const double t1 = 2.5, t2 = 2.5;
  const Eigen::Vector4d x = Simulate<SwitchedTorque>(Frictionless(), q0, u0, t1 + t2, Eigen::VectorXd(tau1),
                                                     Eigen::VectorXd(tau2), switch_tick);
  for (int i = 0; i < 2; ++i) {
    const double a1 = tau1[i] / kMass, a2 = tau2[i] / kMass;
    const double q1 = q0[i] + u0[i] * t1 + 0.5 * a1 * t1 * t1, u1 = u0[i] + a1 * t1;
    const double q_expected = q1 + u1 * t2 + 0.5 * a2 * t2 * t2, u_expected = u1 + a2 * t2;
    EXPECT_NEAR(x[i], q_expected, 1e-8 * std::abs(q_expected));
    EXPECT_NEAR(x[2 + i], u_expected, 1e-8 * std::abs(u_expected));
  }
}

TEST(PlanarPointMassPlantTest, ViscousCoulombPhaseMatchesClosedForm) {
  // While u >= 0.3 m/s the Stribeck term is below 0.5 exp(-9) N and tanh(u/v_eps) = 1 to 1e-26, so
  // m u' = -b u - Fc: u(t) = (u0 + Fc/b) e^(-b t/m) - Fc/b, q(t) = q0 + (m/b)(u0 + Fc/b)(1 - e^(-b t/m)) - (Fc/b) t.
  // With u0 = 0.5 m/s, u(0.3 s) ~ 0.389 m/s. The y axis starts and stays at rest (f(0) = 0).
  const Eigen::Vector2d q0(1.0, -0.5), u0(0.5, 0.0);
  const double t = 0.3;
  const Eigen::Vector4d x =
      Simulate<SwitchedTorque>(PlanarPointMassPlant::Params{}, q0, u0, t, Eigen::VectorXd(Eigen::Vector2d::Zero()),
                               Eigen::VectorXd(Eigen::Vector2d::Zero()), std::int64_t{0});
  const double c = u0[0] + kCoulomb / kViscous, decay = std::exp(-kViscous * t / kMass);
  const double u_expected = c * decay - kCoulomb / kViscous;
  const double q_expected = q0[0] + kMass / kViscous * c * (1.0 - decay) - kCoulomb / kViscous * t;
  ASSERT_GT(u_expected, 0.3);
  EXPECT_NEAR(x[2], u_expected, 1e-7);
  EXPECT_NEAR(x[0], q_expected, 1e-7);
  EXPECT_EQ(x[1], q0[1]);
  EXPECT_EQ(x[3], 0.0);
}

TEST(PlanarPointMassPlantTest, FrictionBringsTheMassToRestMonotonically) {
  DiagramBuilder builder;
  auto& source = builder.Add<HeldTorque>("torque", 2);
  auto& plant = builder.Add<PlanarPointMassPlant>("plant", PlanarPointMassPlant::Params{});
  builder.Connect(source.output("tau"), plant.input("tau"));
  const Diagram diagram = builder.Build();
  SimulatorOptions options;
  options.tick_period_sec = 0.01;
  Simulator simulator(diagram, options);
  const Eigen::Vector2d q0(0.2, 0.1), u0(0.6, -0.35);
  plant.SetState(simulator.context(), q0, u0);
  std::vector<Eigen::Vector4d> log;
  log.reserve(501);
  simulator.AddMonitor([&](const Context& context) { log.emplace_back(context.continuous_state(plant)); });
  simulator.Initialize();
  simulator.AdvanceTo(5.0);
  ASSERT_EQ(log.size(), 501u);  // ticks 0..500: the monitors also see the final state
  EXPECT_EQ(log.back(), Eigen::Vector4d(simulator.context().continuous_state(plant)));
  for (std::size_t k = 1; k < log.size(); ++k) {
    for (int i = 0; i < 2; ++i) {
      // Speed never grows and the motion never reverses (friction is odd and zero only at rest).
      EXPECT_LE(std::abs(log[k][2 + i]), std::abs(log[k - 1][2 + i])) << "tick " << k << " axis " << i;
      EXPECT_GE(log[k][2 + i] * u0[i], 0.0) << "tick " << k << " axis " << i;
      // Position moves monotonically in the initial direction.
      EXPECT_GE((log[k][i] - log[k - 1][i]) * u0[i], 0.0) << "tick " << k << " axis " << i;
    }
  }
  const Eigen::Vector4d& final_state = log.back();
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(std::abs(final_state[2 + i]), 1e-9) << "axis " << i << " still moving";
    // Friction is at least b|u|, so the travel is at most m |u0| / b (the viscous-only distance), and
    // at least the distance under the strongest friction b|u| + Fs: (m/b)(|u0| - (Fs/b) ln(1 + b|u0|/Fs)).
    const double travel = std::abs(final_state[i] - q0[i]);
    const double speed = std::abs(u0[i]);
    EXPECT_LT(travel, kMass * speed / kViscous);
    EXPECT_GT(travel, kMass / kViscous * (speed - kStatic / kViscous * std::log(1.0 + kViscous * speed / kStatic)));
  }
}

}  // namespace
}  // namespace idlearn
