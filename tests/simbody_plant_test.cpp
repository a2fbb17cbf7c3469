// Behaviour of the generic SimbodyPlant block, exercised through its planar point-mass subclass (tests
// cannot build a Simbody model themselves: Simbody headers are compiled only inside plants/).
#include "plants/simbody_plant.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <random>
#include <stdexcept>
#include <thread>
#include <vector>

#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "plants/planar_point_mass_plant.h"
#include "tests/allocation_counter.h"

namespace idlearn {
namespace {

/// Test source: outputs its discrete state "value" (set by the test), reading no input.
class HeldForce final : public Block {
 public:
  explicit HeldForce(int size) {
    value_ = DeclareDiscreteState("value", Eigen::VectorXd::Zero(size));
    DeclareOutputPort("tau", size, &HeldForce::CalcTau, DependsOn::Nothing());
  }
  DiscreteStateIndex value() const { return value_; }

 private:
  void CalcTau(const BlockContext& context, VectorView tau) const { tau = context.discrete_state(value_); }
  DiscreteStateIndex value_;
};

/// Test source with a periodic update: tau[k] = amplitude * sin(k / 7) per axis (piecewise constant).
class SteppedForce final : public Block {
 public:
  SteppedForce(int size, double amplitude, double period_sec) : amplitude_(amplitude) {
    value_ = DeclareDiscreteState("value", Eigen::VectorXd::Zero(size));
    DeclareOutputPort("tau", size, &SteppedForce::CalcTau, DependsOn::Nothing());
    DeclarePeriodicUpdate(period_sec, &SteppedForce::Update);
  }

 private:
  void CalcTau(const BlockContext& context, VectorView tau) const { tau = context.discrete_state(value_); }
  void Update(const BlockContext& context, DiscreteValues& next) const {
    VectorView tau = next.get(value_);
    for (Eigen::Index i = 0; i < tau.size(); ++i) {
      tau[i] = amplitude_ * std::sin(static_cast<double>(context.tick() + 1) / 7.0 + static_cast<double>(i));
    }
  }
  double amplitude_;
  DiscreteStateIndex value_;
};

struct Rig {
  explicit Rig(const PlanarPointMassPlant::Params& params = PlanarPointMassPlant::Params{}) {
    DiagramBuilder builder;
    source = &builder.Add<HeldForce>("force", 2);
    plant = &builder.Add<PlanarPointMassPlant>("plant", params);
    builder.Connect(source->output("tau"), plant->input("tau"));
    diagram = std::make_unique<Diagram>(builder.Build());
  }
  HeldForce* source = nullptr;
  SimbodyPlant* plant = nullptr;
  std::unique_ptr<Diagram> diagram;
};

Eigen::Vector4d Derivatives(const Rig& rig, Context& context) {
  rig.diagram->EvaluateOutputs(context);
  Eigen::Vector4d xdot;
  rig.plant->CalcTimeDerivatives(context.block_context(rig.plant->index()), VectorView(xdot.data(), 4));
  return xdot;
}

TEST(SimbodyPlantTest, DeclaresPortsAndState) {
  const PlanarPointMassPlant plant;
  ASSERT_EQ(plant.num_inputs(), 1);
  EXPECT_EQ(plant.input_name(plant.tau_input().index), "tau");
  EXPECT_EQ(plant.input_size(0), 2);
  ASSERT_EQ(plant.num_outputs(), 2);
  EXPECT_EQ(plant.output_name(plant.q_output().index), "q");
  EXPECT_EQ(plant.output_name(plant.qdot_output().index), "qdot");
  EXPECT_EQ(plant.output_size(0), 2);
  EXPECT_EQ(plant.output_size(1), 2);
  EXPECT_TRUE(plant.output_dependencies(0).empty());
  EXPECT_TRUE(plant.output_dependencies(1).empty());
  EXPECT_EQ(plant.continuous_state_size(), 4);
  EXPECT_EQ(plant.DefaultState(), Eigen::VectorXd::Zero(4));
  EXPECT_EQ(plant.default_continuous_state(), plant.DefaultState());
  EXPECT_FALSE(plant.has_periodic_update());
}

TEST(SimbodyPlantTest, StateSettersAndOutputs) {
  Rig rig;
  auto context = rig.diagram->CreateContext();
  const SimbodyPlant& plant = *rig.plant;
  plant.SetState(*context, Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(3.0, 4.0));
  EXPECT_EQ(Eigen::VectorXd(context->continuous_state(plant)), Eigen::Vector4d(1.0, 2.0, 3.0, 4.0));
  plant.SetPositions(*context, Eigen::Vector2d(-1.0, -2.0));
  EXPECT_EQ(Eigen::VectorXd(plant.GetPositions(*context)), Eigen::Vector2d(-1.0, -2.0));
  EXPECT_EQ(Eigen::VectorXd(plant.GetVelocities(*context)), Eigen::Vector2d(3.0, 4.0));
  plant.SetVelocities(*context, Eigen::Vector2d(0.5, -0.5));
  EXPECT_EQ(Eigen::VectorXd(context->continuous_state(plant)), Eigen::Vector4d(-1.0, -2.0, 0.5, -0.5));
  rig.diagram->EvaluateOutputs(*context);
  EXPECT_EQ(Eigen::VectorXd(context->output(plant.q_output())), Eigen::Vector2d(-1.0, -2.0));
  EXPECT_EQ(Eigen::VectorXd(context->output(plant.qdot_output())), Eigen::Vector2d(0.5, -0.5));
  EXPECT_THROW(plant.SetState(*context, Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero()), std::invalid_argument);
  EXPECT_THROW(plant.SetPositions(*context, Eigen::VectorXd::Zero(1)), std::invalid_argument);
  EXPECT_THROW(plant.SetVelocities(*context, Eigen::VectorXd::Zero(3)), std::invalid_argument);
  Rig other;
  auto foreign = other.diagram->CreateContext();
  EXPECT_THROW(plant.SetState(*foreign, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()), std::invalid_argument);
}

TEST(SimbodyPlantTest, TauInputMustBeConnected) {
  DiagramBuilder builder;
  builder.Add<PlanarPointMassPlant>("plant");
  EXPECT_THROW(builder.Build(), std::invalid_argument);
}

TEST(SimbodyPlantTest, ContextsDoNotShareSimbodyState) {
  // Interleaved evaluations in two Contexts of one Diagram give what each gives alone: x'' = (tau - f(u)) / m.
  Rig rig(PlanarPointMassPlant::Params{});
  auto a = rig.diagram->CreateContext();
  auto b = rig.diagram->CreateContext();
  rig.plant->SetState(*a, Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d(0.5, -0.3));
  rig.plant->SetState(*b, Eigen::Vector2d(-3.0, 4.0), Eigen::Vector2d(0.0, 0.0));
  a->SetDiscreteState(*rig.source, rig.source->value(), Eigen::Vector2d(1.0, 2.0));
  b->SetDiscreteState(*rig.source, rig.source->value(), Eigen::Vector2d(-4.0, 8.0));
  const Eigen::Vector4d xa = Derivatives(rig, *a);
  const Eigen::Vector4d xb = Derivatives(rig, *b);
  EXPECT_EQ(Derivatives(rig, *a), xa);
  EXPECT_EQ(Derivatives(rig, *b), xb);
  EXPECT_NEAR(xb[2], -4.0 / 5.0, 1e-14);  // at rest no friction acts
  EXPECT_NEAR(xb[3], 8.0 / 5.0, 1e-14);
  EXPECT_LT(xa[2], 1.0 / 5.0);  // friction opposes u_x > 0
  EXPECT_GT(xa[3], 2.0 / 5.0);  // and u_y < 0
}

TEST(SimbodyPlantTest, AllocationFreeDynamicsAgreeWithSimbodyForwardDynamics) {
  // CalcAcceleration (the derivative path) vs CalcReferenceAcceleration (Simbody's realize(Acceleration))
  // vs the closed form (tau - f(u)) / m, with f evaluated here from the default coefficients.
  Rig rig(PlanarPointMassPlant::Params{});
  auto context = rig.diagram->CreateContext();
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Vector2d q(3.0 * uniform(rng), 3.0 * uniform(rng));
    const Eigen::Vector2d u(0.6 * uniform(rng), 0.05 * uniform(rng));
    const Eigen::Vector2d tau(8.0 * uniform(rng), 8.0 * uniform(rng));
    const Eigen::VectorXd fast = rig.plant->CalcAcceleration(q, u, tau);
    const Eigen::VectorXd reference = rig.plant->CalcReferenceAcceleration(q, u, tau);
    rig.plant->SetState(*context, q, u);
    context->SetDiscreteState(*rig.source, rig.source->value(), tau);
    const Eigen::Vector4d xdot = Derivatives(rig, *context);
    for (int i = 0; i < 2; ++i) {
      const double v = u[i];
      const double f = 2.0 * v + (1.0 + 0.5 * std::exp(-(v / 0.1) * (v / 0.1))) * std::tanh(v / 0.01);
      const double expected = (tau[i] - f) / 5.0;
      EXPECT_NEAR(reference[i], expected, 1e-13 * (1.0 + std::abs(expected)));
      EXPECT_NEAR(fast[i], expected, 1e-13 * (1.0 + std::abs(expected)));
      EXPECT_EQ(xdot[2 + i], fast[i]);
    }
  }
  EXPECT_THROW(rig.plant->CalcAcceleration(Eigen::Vector3d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()),
               std::invalid_argument);
  EXPECT_THROW(
      rig.plant->CalcReferenceAcceleration(Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero(), Eigen::Vector3d::Zero()),
      std::invalid_argument);
}

TEST(SimbodyPlantTest, DerivativesDoNotAllocate) {
  Rig rig(PlanarPointMassPlant::Params{});
  auto context = rig.diagram->CreateContext();
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<Eigen::VectorXd> states(64, Eigen::VectorXd(4)), forces(64, Eigen::VectorXd(2));
  for (auto& x : states) x = Eigen::Vector4d(uniform(rng), uniform(rng), uniform(rng), uniform(rng));
  for (auto& f : forces) f = 10.0 * Eigen::Vector2d(uniform(rng), uniform(rng));
  const BlockContext plant_context = context->block_context(rig.plant->index());
  Eigen::Vector4d xdot;
  VectorView derivatives(xdot.data(), 4);
  rig.plant->CalcTimeDerivatives(plant_context, derivatives);  // first call (may allocate)
  double sum = 0.0;
  {
    testing::ScopedAllocationCounter counter;
    for (std::size_t k = 0; k < states.size(); ++k) {
      context->SetContinuousState(*rig.plant, states[k]);
      context->SetDiscreteState(*rig.source, rig.source->value(), forces[k]);
      rig.diagram->EvaluateOutputs(*context);
      rig.plant->CalcTimeDerivatives(plant_context, derivatives);
      sum += xdot.sum();
    }
    EXPECT_EQ(counter.count(), 0);
  }
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(SimbodyPlantTest, FirstDerivativeInAFreshContextDoesNotAllocate) {
  // The workspace is warmed up when the Context is created.
  Rig rig(PlanarPointMassPlant::Params{});
  auto context = rig.diagram->CreateContext();
  rig.plant->SetState(*context, Eigen::Vector2d(0.3, 0.1), Eigen::Vector2d(-0.2, 0.7));
  Eigen::Vector4d xdot;
  {
    testing::ScopedAllocationCounter counter;
    rig.diagram->EvaluateOutputs(*context);
    rig.plant->CalcTimeDerivatives(context->block_context(rig.plant->index()), VectorView(xdot.data(), 4));
    EXPECT_EQ(counter.count(), 0);
  }
  EXPECT_EQ(xdot[0], -0.2);
}

Eigen::Vector4d RunSteppedForce(const Diagram& diagram, const SimbodyPlant& plant, double t_final,
                                std::int64_t* allocations = nullptr) {
  Simulator simulator(diagram);
  plant.SetState(simulator.context(), Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.3, -0.1));
  simulator.Initialize();
  simulator.Step();
  if (allocations) {
    testing::ScopedAllocationCounter counter;
    simulator.AdvanceTo(t_final);
    *allocations = counter.count();
  } else {
    simulator.AdvanceTo(t_final);
  }
  return simulator.context().continuous_state(plant);
}

Diagram BuildSteppedForceDiagram(const SimbodyPlant** plant) {
  DiagramBuilder builder;
  auto& source = builder.Add<SteppedForce>("force", 2, 3.0, 0.01);
  auto& p = builder.Add<PlanarPointMassPlant>("plant");
  builder.Connect(source.output("tau"), p.input("tau"));
  *plant = &p;
  return builder.Build();
}

TEST(SimbodyPlantTest, SimulatorStepsWithThePlantDoNotAllocate) {
  const SimbodyPlant* plant = nullptr;
  const Diagram diagram = BuildSteppedForceDiagram(&plant);
  std::int64_t allocations = -1;
  const Eigen::Vector4d x = RunSteppedForce(diagram, *plant, 1.0, &allocations);
  EXPECT_EQ(allocations, 0);
  EXPECT_TRUE(x.allFinite());
}

TEST(SimbodyPlantTest, ParallelSimulatorsShareOneDiagram) {
  const SimbodyPlant* plant = nullptr;
  const Diagram diagram = BuildSteppedForceDiagram(&plant);
  const Eigen::Vector4d serial = RunSteppedForce(diagram, *plant, 1.0);
  Eigen::Vector4d parallel[2];
  std::thread first([&] { parallel[0] = RunSteppedForce(diagram, *plant, 1.0); });
  std::thread second([&] { parallel[1] = RunSteppedForce(diagram, *plant, 1.0); });
  first.join();
  second.join();
  EXPECT_EQ(parallel[0], serial);
  EXPECT_EQ(parallel[1], serial);
}

}  // namespace
}  // namespace idlearn
