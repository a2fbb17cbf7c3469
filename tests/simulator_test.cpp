#include "blocks/framework/simulator.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "blocks/constant_source.h"
#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "diagrams/planar/planar_config.h"
#include "diagrams/planar/planar_scenario.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

/// Counts its periodic updates (output "count", reading no input) and, in a second state value, the
/// updates at which the Context's time was not exactly tick * `base_tick_sec`.
class UpdateCounter final : public Block {
 public:
  UpdateCounter(double period_sec, double base_tick_sec) : base_tick_sec_(base_tick_sec) {
    state_ = DeclareDiscreteState("count_and_mismatches", Eigen::VectorXd::Zero(2));
    DeclareOutputPort(
        "count", 1, [this](const BlockContext& c, VectorView out) { out[0] = c.discrete_state(state_)[0]; },
        DependsOn::Nothing());
    DeclarePeriodicUpdate(period_sec, &UpdateCounter::Update);
  }
  DiscreteStateIndex state() const { return state_; }

 private:
  void Update(const BlockContext& c, DiscreteValues& next) const {
    VectorView values = next.get(state_);
    values[0] += 1.0;
    if (c.time_sec() != static_cast<double>(c.tick()) * base_tick_sec_) values[1] += 1.0;
  }
  double base_tick_sec_;
  DiscreteStateIndex state_;
};

/// Holds a value x (output "x", reading no input); its update copies input "other": x[k+1] = other[k].
class CopyOther final : public Block {
 public:
  explicit CopyOther(double initial) {
    other_ = DeclareInputPort("other", 1);
    x_ = DeclareDiscreteState("x", Eigen::VectorXd::Constant(1, initial));
    DeclareOutputPort(
        "x", 1, [this](const BlockContext& c, VectorView out) { out = c.discrete_state(x_); }, DependsOn::Nothing());
    DeclarePeriodicUpdate(0.01,
                          [this](const BlockContext& c, DiscreteValues& next) { next.get(x_) = c.input(other_); });
  }
  DiscreteStateIndex x() const { return x_; }

 private:
  InputPort other_;
  DiscreteStateIndex x_;
};

/// u[k] = Script(k): output "u" is the state, which the update sets to Script(k + 1).
class ScriptedInput final : public Block {
 public:
  static double Script(std::int64_t k) { return std::sin(0.7 * static_cast<double>(k)) + static_cast<double>(k % 3); }
  explicit ScriptedInput(double period_sec) {
    u_ = DeclareDiscreteState("u", Eigen::VectorXd::Constant(1, Script(0)));
    DeclareOutputPort(
        "u", 1, [this](const BlockContext& c, VectorView out) { out = c.discrete_state(u_); }, DependsOn::Nothing());
    DeclarePeriodicUpdate(
        period_sec, [this](const BlockContext& c, DiscreteValues& next) { next.get(u_)[0] = Script(c.tick() + 1); });
  }

 private:
  DiscreteStateIndex u_;
};

/// Continuous state (x1, x2) with x1' = u and x2' = -x2 + u; output "x" reads no input.
class ContinuousPlant final : public Block {
 public:
  ContinuousPlant() {
    u_ = DeclareInputPort("u", 1);
    DeclareContinuousState(Eigen::Vector2d(0.5, 0.25));
    DeclareTimeDerivatives(&ContinuousPlant::CalcDerivatives);
    DeclareOutputPort(
        "x", 2, [](const BlockContext& c, VectorView out) { out = c.continuous_state(); }, DependsOn::Nothing());
  }
  void CalcDerivatives(const BlockContext& c, VectorView xdot) const {
    const double u = c.input(u_)[0];
    xdot[0] = u;
    xdot[1] = -c.continuous_state()[1] + u;
  }

 private:
  InputPort u_;
};

TEST(SimulatorTest, IntegerTickSchedulingOverAMillionTicks) {
  constexpr double kTick = 0.001;
  constexpr std::int64_t kTicks = 1000000;
  DiagramBuilder builder;
  auto& fast = builder.Add<UpdateCounter>("fast", kTick, kTick);
  auto& slow = builder.Add<UpdateCounter>("slow", 0.003, kTick);
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  ASSERT_EQ(simulator.tick_period_sec(), kTick);
  // The monitor sees, at tick k, the counts of the updates at ticks < k.
  std::int64_t k = 0, schedule_errors = 0;
  simulator.AddMonitor([&](const Context& context) {
    const double fast_count = context.output(fast.output("count"))[0];
    const double slow_count = context.output(slow.output("count"))[0];
    if (context.tick() != k || fast_count != static_cast<double>(k) || slow_count != static_cast<double>((k + 2) / 3)) {
      ++schedule_errors;
    }
    ++k;
  });
  simulator.Initialize();
  for (std::int64_t i = 0; i < kTicks; ++i) simulator.Step();

  const Context& context = simulator.context();
  EXPECT_EQ(schedule_errors, 0);
  EXPECT_EQ(context.discrete_state(fast, fast.state())[0], 1000000.0);
  EXPECT_EQ(context.discrete_state(slow, slow.state())[0], 333334.0);  // ticks 0, 3, ..., 999999
  EXPECT_EQ(context.discrete_state(fast, fast.state())[1], 0.0) << "time != tick * period at some update";
  EXPECT_EQ(context.discrete_state(slow, slow.state())[1], 0.0) << "time != tick * period at some update";
  EXPECT_EQ(context.tick(), kTicks);
  const double exact = static_cast<double>(kTicks) * kTick;
  EXPECT_EQ(context.time_sec(), exact);  // bitwise
  // Why it matters: summing the period drifts by far more than one ulp.
  double accumulated = 0.0;
  for (std::int64_t i = 0; i < kTicks; ++i) accumulated += kTick;
  EXPECT_GT(std::abs(accumulated - exact), 1e-9);
  EXPECT_NE(context.time_sec(), accumulated);
}

TEST(SimulatorTest, AdvanceToStepsTheTicksThatStartBeforeTheTarget) {
  DiagramBuilder builder;
  auto& counter = builder.Add<UpdateCounter>("counter", 0.01, 0.01);
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  simulator.Initialize();
  simulator.AdvanceTo(0.3);  // 0.3 / 0.01 = 29.999999999999996
  EXPECT_EQ(simulator.context().tick(), 30);
  EXPECT_EQ(simulator.context().time_sec(), 30.0 * 0.01);
  EXPECT_EQ(simulator.context().discrete_state(counter, counter.state())[0], 30.0);
  simulator.AdvanceTo(0.3);  // already there
  EXPECT_EQ(simulator.context().tick(), 30);
  simulator.AdvanceTo(0.305);
  EXPECT_EQ(simulator.context().tick(), 31);
}

TEST(SimulatorTest, AllUpdatesOfATickReadTheSameValues) {
  // Each block's next state is the other's current state: with output-then-update they swap every tick.
  DiagramBuilder builder;
  auto& a = builder.Add<CopyOther>("a", 1.0);
  auto& b = builder.Add<CopyOther>("b", 2.0);
  builder.Connect(a.output("x"), b.input("other"));
  builder.Connect(b.output("x"), a.input("other"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  std::vector<double> seen_a, seen_b;
  simulator.AddMonitor([&](const Context& context) {
    seen_a.push_back(context.output(a.output("x"))[0]);
    seen_b.push_back(context.output(b.output("x"))[0]);
  });
  simulator.Initialize();
  for (int k = 0; k < 7; ++k) simulator.Step();
  for (int k = 0; k < 7; ++k) {
    EXPECT_EQ(seen_a[k], k % 2 == 0 ? 1.0 : 2.0) << "tick " << k;
    EXPECT_EQ(seen_b[k], k % 2 == 0 ? 2.0 : 1.0) << "tick " << k;
  }
  EXPECT_EQ(simulator.context().discrete_state(a, a.x())[0], 2.0);  // after 7 swaps
  EXPECT_EQ(simulator.context().discrete_state(b, b.x())[0], 1.0);
}

TEST(SimulatorTest, ContinuousStateSeesTheInputsHeldOverEachTick) {
  constexpr double kTick = 0.01;
  constexpr int kTicks = 200;
  DiagramBuilder builder;
  auto& input = builder.Add<ScriptedInput>("input", kTick);
  auto& plant = builder.Add<ContinuousPlant>("plant");
  builder.Connect(input.output("u"), plant.input("u"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  std::vector<Eigen::Vector2d> seen;
  simulator.AddMonitor([&](const Context& context) { seen.push_back(context.output(plant.output("x"))); });
  simulator.Initialize();
  for (int k = 0; k < kTicks; ++k) simulator.Step();
  ASSERT_EQ(seen.size(), static_cast<std::size_t>(kTicks + 1));  // ticks 0..kTicks, the final state included
  EXPECT_EQ(seen.back(), Eigen::Vector2d(simulator.context().continuous_state(plant)));

  // Exact solutions with u held at Script(k) over [t_k, t_k+1).
  double x1 = 0.5, x2 = 0.25, max_error1 = 0.0, max_error2 = 0.0;
  const double decay = std::exp(-kTick);
  for (int k = 0; k <= kTicks; ++k) {
    max_error1 = std::max(max_error1, std::abs(seen[k][0] - x1));
    max_error2 = std::max(max_error2, std::abs(seen[k][1] - x2));
    const double u = ScriptedInput::Script(k);
    x1 += u * kTick;
    x2 = u + (x2 - u) * decay;
  }
  EXPECT_LT(max_error1, 1e-11);  // piecewise linear: exact for any Runge-Kutta method
  EXPECT_LT(max_error2, 1e-7);   // integrator tolerance 1e-8
  // A one-tick shift of the hold (u[k+1] over [t_k, t_k+1)) would be visible by orders of magnitude.
  double shifted = 0.5;
  for (int k = 0; k < kTicks; ++k) shifted += ScriptedInput::Script(k + 1) * kTick;
  EXPECT_GT(std::abs(shifted - seen[kTicks][0]), 1e-3);
}

TEST(SimulatorTest, OutputsAfterAStepBelongToTheNewStateAndTheFinalSampleIsLogged) {
  constexpr double kTick = 0.01;
  DiagramBuilder builder;
  auto& input = builder.Add<ScriptedInput>("input", kTick);
  auto& plant = builder.Add<ContinuousPlant>("plant");
  builder.Connect(input.output("u"), plant.input("u"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  std::vector<double> times;
  simulator.AddMonitor([&](const Context& context) { times.push_back(context.time_sec()); });
  simulator.Initialize();
  const Context& context = simulator.context();
  EXPECT_TRUE(context.outputs_current());
  EXPECT_EQ(context.output(input.output("u"))[0], ScriptedInput::Script(0));
  for (int k = 1; k <= 5; ++k) {
    simulator.Step();
    // The outputs are those of the new tick's state, not of the tick before.
    EXPECT_TRUE(context.outputs_current());
    EXPECT_EQ(context.tick(), k);
    EXPECT_EQ(context.output(input.output("u"))[0], ScriptedInput::Script(k)) << "tick " << k;
    EXPECT_EQ(Eigen::Vector2d(context.output(plant.output("x"))), Eigen::Vector2d(context.continuous_state(plant)));
  }
  // 1 s at 0.01 s: 101 samples, t = 0 .. 1.00 s.
  simulator.AdvanceTo(1.0);
  ASSERT_EQ(times.size(), 101u);
  for (std::size_t k = 0; k < times.size(); ++k) EXPECT_EQ(times[k], static_cast<double>(k) * kTick);
}

TEST(SimulatorTest, AContextChangedBetweenStepsIsEvaluatedAgainBeforeTheUpdates) {
  DiagramBuilder builder;
  auto& a = builder.Add<CopyOther>("a", 1.0);
  auto& b = builder.Add<CopyOther>("b", 2.0);
  builder.Connect(a.output("x"), b.input("other"));
  builder.Connect(b.output("x"), a.input("other"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  int evaluations = 0;
  simulator.AddMonitor([&](const Context&) { ++evaluations; });
  simulator.Initialize();
  simulator.Step();
  EXPECT_EQ(evaluations, 2);
  EXPECT_EQ(simulator.context().output(a.output("x"))[0], 2.0);
  // Set a's state by hand: the outputs are stale until the next step evaluates them, so b copies 7.
  simulator.context().SetDiscreteState(a, a.x(), Eigen::VectorXd::Constant(1, 7.0));
  EXPECT_FALSE(simulator.context().outputs_current());
  simulator.Step();
  EXPECT_EQ(evaluations, 4);  // the re-evaluation at tick 1 and the one at tick 2
  EXPECT_EQ(simulator.context().discrete_state(b, b.x())[0], 7.0);
  EXPECT_EQ(simulator.context().output(b.output("x"))[0], 7.0);
}

TEST(SimulatorTest, ThrowsWithoutATickPeriod) {
  DiagramBuilder builder;
  auto& input = builder.Add<ConstantSource>("input", Eigen::VectorXd::Constant(1, 2.0));
  auto& plant = builder.Add<ContinuousPlant>("plant");
  builder.Connect(input.output("value"), plant.input("u"));
  const Diagram diagram = builder.Build();
  ASSERT_EQ(diagram.tick_period_sec(), 0.0);
  EXPECT_THROWS_MESSAGE(Simulator simulator(diagram), std::invalid_argument, "tick_period_sec");
  SimulatorOptions options;
  options.tick_period_sec = -1.0;
  EXPECT_THROW({ Simulator refused(diagram, options); }, std::invalid_argument);
  options.tick_period_sec = 0.05;
  Simulator simulator(diagram, options);
  simulator.Initialize();
  simulator.AdvanceTo(1.0);
  EXPECT_EQ(simulator.context().tick(), 20);
  EXPECT_NEAR(simulator.context().continuous_state(plant)[0], 0.5 + 2.0 * 1.0, 1e-12);
}

TEST(SimulatorTest, StepBeforeInitializeThrows) {
  DiagramBuilder builder;
  builder.Add<UpdateCounter>("counter", 0.01, 0.01);
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  EXPECT_THROW(simulator.Step(), std::logic_error);
}

TEST(SimulatorTest, ATickPeriodOtherThanTheDiagramsBaseTickIsRejected) {
  // Update periods are counted in the diagram's base ticks: a 10 ms block under a 5 ms simulator tick
  // would update every 5 ms, so such a simulator is refused, naming both periods.
  DiagramBuilder builder;
  builder.Add<UpdateCounter>("counter", 0.01, 0.01);
  const Diagram diagram = builder.Build();
  SimulatorOptions options;
  options.tick_period_sec = 0.005;
  EXPECT_THROWS_MESSAGE(Simulator simulator(diagram, options), std::invalid_argument, "tick_period_sec", "0.005",
                        "0.01");
  options.tick_period_sec = 0.01;  // equal to the base tick: accepted
  EXPECT_NO_THROW(Simulator simulator(diagram, options));
}

/// Per-tick torques and the final plant state of one run of the planar diagram (or the error it threw).
struct Trajectory {
  std::vector<double> torques;
  std::vector<double> final_state;
  std::string error;
};

Trajectory RunPlanar(const PlanarScenario& scenario, std::uint64_t seed, int ticks) {
  Trajectory result;
  try {
    const Diagram& diagram = scenario.diagram();
    const OutputPort torque = diagram.GetBlock("torque").output("sum");
    Simulator simulator(diagram);
    scenario.SetInitialConditions(simulator.context());
    simulator.context().SetRandomSeed(seed);
    result.torques.reserve(2 * ticks);
    simulator.AddMonitor([&](const Context& context) {
      const auto tau = context.output(torque);
      result.torques.insert(result.torques.end(), tau.data(), tau.data() + tau.size());
    });
    simulator.Initialize();
    for (int k = 0; k < ticks; ++k) simulator.Step();
    const auto x = simulator.context().continuous_state(scenario.plant());
    result.final_state.assign(x.data(), x.data() + x.size());
  } catch (const std::exception& e) {
    result.error = e.what();
  }
  return result;
}

bool BitwiseEqual(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0;
}

/// Runs seeds 1 and 2 of `config` one after the other, then `rounds` times in two threads at once on one
/// Diagram, and checks that every parallel run reproduces its sequential run bit for bit.
void ExpectParallelRunsMatchSequentialOnes(const PlanarConfig& config, int ticks, int rounds) {
  const PlanarScenario scenario(config);
  const Trajectory sequential1 = RunPlanar(scenario, 1, ticks);
  const Trajectory sequential2 = RunPlanar(scenario, 2, ticks);
  ASSERT_EQ(sequential1.error, "");
  ASSERT_EQ(sequential2.error, "");
  ASSERT_FALSE(BitwiseEqual(sequential1.torques, sequential2.torques)) << "the seed changes nothing";
  for (int round = 0; round < rounds; ++round) {
    Trajectory parallel1, parallel2;
    std::thread first([&] { parallel1 = RunPlanar(scenario, 1, ticks); });
    std::thread second([&] { parallel2 = RunPlanar(scenario, 2, ticks); });
    first.join();
    second.join();
    EXPECT_EQ(parallel1.error, "") << "round " << round;
    EXPECT_EQ(parallel2.error, "") << "round " << round;
    EXPECT_TRUE(BitwiseEqual(parallel1.torques, sequential1.torques)) << "round " << round;
    EXPECT_TRUE(BitwiseEqual(parallel1.final_state, sequential1.final_state)) << "round " << round;
    EXPECT_TRUE(BitwiseEqual(parallel2.torques, sequential2.torques)) << "round " << round;
    EXPECT_TRUE(BitwiseEqual(parallel2.final_state, sequential2.final_state)) << "round " << round;
    if (::testing::Test::HasFailure()) return;
  }
}

TEST(SimulatorTest, ParallelContextsOfOneDiagramMatchASequentialRun) {
  PlanarConfig config;  // the planar study, GP+CONST
  config.noise_std = 1e-3;
  ExpectParallelRunsMatchSequentialOnes(config, 120, 1);  // past the GP's 50-point window
}

TEST(SimulatorTest, ParallelPlantIntegrationOnOneDiagramMatchesASequentialRun) {
  // The plant-dominated variant: most of each tick is the Simbody plant's integration.
  PlanarConfig config;
  config.variant = ControllerVariant::kNone;
  config.policy_kp = 25.0;  // feedback, so that the measurement noise (and its seed) reaches the torque
  config.policy_kd = 10.0;
  config.noise_std = 1e-3;
  ExpectParallelRunsMatchSequentialOnes(config, 500, 3);
}

TEST(SimulatorTest, InterleavedContextsOfOneDiagramAreIndependent) {
  PlanarConfig config;
  const PlanarScenario scenario(config);
  const Diagram& diagram = scenario.diagram();
  constexpr int kTicks = 60;
  const Trajectory alone = RunPlanar(scenario, 7, kTicks);
  Simulator a(diagram), b(diagram);
  scenario.SetInitialConditions(a.context());
  scenario.SetInitialConditions(b.context());
  a.context().SetRandomSeed(7);
  b.context().SetRandomSeed(8);
  a.Initialize();
  b.Initialize();
  for (int k = 0; k < kTicks; ++k) {
    a.Step();
    b.Step();
  }
  const auto x = a.context().continuous_state(scenario.plant());
  EXPECT_TRUE(BitwiseEqual(std::vector<double>(x.data(), x.data() + x.size()), alone.final_state));
}

}  // namespace
}  // namespace idlearn
