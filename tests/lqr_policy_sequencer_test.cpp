#include "blocks/lqr_policy_sequencer.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "blocks/constant_source.h"
#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "tests/allocation_counter.h"
#include "tests/discrete_double_integrator.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

constexpr double kDt = 0.01;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

/// The double integrator's LQR gain in closed form (independent of the Riccati solver).
Eigen::RowVector2d ClosedFormGain(double qp, double qv, double r) {
  const double k_position = std::sqrt(qp / r);
  return Eigen::RowVector2d(k_position, std::sqrt(qv / r + 2.0 * k_position));
}

/// Outputs "q" and "qdot" from per-tick tables (reading no input).
class ScriptedJointState final : public Block {
 public:
  ScriptedJointState(std::vector<Eigen::VectorXd> q, std::vector<Eigen::VectorXd> qdot)
      : q_(std::move(q)), qdot_(std::move(qdot)) {
    const int n = static_cast<int>(q_.front().size());
    DeclareOutputPort(
        "q", n, [this](const BlockContext& c, VectorView out) { out = q_.at(c.tick()); }, DependsOn::Nothing());
    DeclareOutputPort(
        "qdot", n, [this](const BlockContext& c, VectorView out) { out = qdot_.at(c.tick()); }, DependsOn::Nothing());
  }

 private:
  std::vector<Eigen::VectorXd> q_, qdot_;
};

LqrPolicySequencer::Params TwoJointParams(std::vector<Eigen::VectorXd> goals) {
  LqrPolicySequencer::Params params;
  params.goals = std::move(goals);
  params.position_weight = Eigen::VectorXd::Constant(1, 16.0);
  params.velocity_weight = Eigen::VectorXd::Constant(1, 8.0);
  params.effort_weight = Eigen::VectorXd::Constant(1, 1.0);
  params.max_acceleration = Eigen::VectorXd::Constant(1, kInf);
  params.position_tolerance = 0.1;
  params.velocity_tolerance = 0.2;
  params.timeout_sec = 10.0;
  params.period_sec = kDt;
  return params;
}

struct Trace {
  std::vector<Eigen::VectorXd> qdd_desired, goal;
  std::vector<int> goal_index;
  std::int64_t switches = 0, timeouts = 0, completed = 0, rejected = 0;
};

/// Runs the sequencer on scripted (q, qdot) rows 0..K with K steps: K updates, K + 1 evaluations.
Trace RunScripted(const LqrPolicySequencer::Params& params, const std::vector<Eigen::VectorXd>& q,
                  const std::vector<Eigen::VectorXd>& qdot) {
  DiagramBuilder builder;
  auto& script = builder.Add<ScriptedJointState>("script", q, qdot);
  auto& sequencer = builder.Add<LqrPolicySequencer>("sequencer", params);
  builder.Connect(script.output("q"), sequencer.input("q"));
  builder.Connect(script.output("qdot"), sequencer.input("qdot"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  Trace trace;
  simulator.AddMonitor([&](const Context& c) {
    trace.qdd_desired.push_back(c.output(sequencer.output("qdd_desired")));
    trace.goal.push_back(c.output(sequencer.output("goal")));
    trace.goal_index.push_back(static_cast<int>(c.output(sequencer.output("goal_index"))[0]));
  });
  simulator.Initialize();
  for (std::size_t k = 0; k + 1 < q.size(); ++k) simulator.Step();
  const Context& context = simulator.context();
  trace.switches = sequencer.Switches(context);
  trace.timeouts = sequencer.Timeouts(context);
  trace.completed = sequencer.CompletedSequences(context);
  trace.rejected = sequencer.RejectedSamples(context);
  EXPECT_EQ(sequencer.GoalIndex(context), trace.goal_index.back());
  return trace;
}

/// qdd_desired of a sequencer with one goal `goal` at constant (q, qdot).
Eigen::VectorXd CommandAt(LqrPolicySequencer::Params params, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
  DiagramBuilder builder;
  auto& q_source = builder.Add<ConstantSource>("q", q);
  auto& qdot_source = builder.Add<ConstantSource>("qdot", qdot);
  auto& sequencer = builder.Add<LqrPolicySequencer>("sequencer", params);
  builder.Connect(q_source.output("value"), sequencer.input("q"));
  builder.Connect(qdot_source.output("value"), sequencer.input("qdot"));
  const Diagram diagram = builder.Build();
  auto context = diagram.CreateContext();
  diagram.EvaluateOutputs(*context);
  return context->output(sequencer.output("qdd_desired"));
}

TEST(LqrPolicySequencerTest, CommandIsMinusTheClosedFormGainTimesTheError) {
  LqrPolicySequencer::Params params = TwoJointParams({Eigen::Vector3d(0.3, -1.2, 2.0)});
  params.position_weight = Eigen::Vector3d(16.0, 100.0, 0.5);
  params.velocity_weight = Eigen::Vector3d(8.0, 0.0, 3.0);
  params.effort_weight = Eigen::Vector3d(1.0, 4.0, 0.25);
  const Eigen::Vector3d q(0.1, -1.0, 2.5), qdot(0.4, -0.3, 0.2);
  const Eigen::VectorXd command = CommandAt(params, q, qdot);
  const LqrPolicySequencer sequencer(params);
  for (int j = 0; j < 3; ++j) {
    const Eigen::RowVector2d k =
        ClosedFormGain(params.position_weight[j], params.velocity_weight[j], params.effort_weight[j]);
    const double expected = -(k(0) * (q[j] - params.goals[0][j]) + k(1) * qdot[j]);
    EXPECT_NEAR(command[j], expected, 1e-9 * (1.0 + std::abs(expected))) << "joint " << j;
    EXPECT_LT((sequencer.Gain(j) - k).cwiseAbs().maxCoeff(), 1e-9) << "joint " << j;
  }
  // Shared weights (one value each) give every joint the same gain.
  const LqrPolicySequencer shared(TwoJointParams({Eigen::Vector3d::Zero()}));
  for (int j = 0; j < 3; ++j) EXPECT_LT((shared.Gain(j) - ClosedFormGain(16.0, 8.0, 1.0)).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(LqrPolicySequencerTest, CommandIsClippedAtTheAccelerationLimit) {
  LqrPolicySequencer::Params params = TwoJointParams({Eigen::Vector3d::Zero()});
  params.max_acceleration = Eigen::Vector3d(2.0, 3.0, 100.0);
  // K = [4, 4]: unclipped commands -4 * (e + v) = -8, +12, -2.
  const Eigen::VectorXd command = CommandAt(params, Eigen::Vector3d(1.0, -2.0, 0.25), Eigen::Vector3d(1.0, -1.0, 0.25));
  EXPECT_EQ(command[0], -2.0);
  EXPECT_EQ(command[1], 3.0);
  EXPECT_NEAR(command[2], -2.0, 1e-9);
}

TEST(LqrPolicySequencerTest, SwitchesExactlyWhenBothTolerancesHold) {
  // eps_q = 0.1, eps_v = 0.2 (strict); goals g0 = (0, 0), g1 = (1, -1), g2 = (2, 0.5).
  const std::vector<Eigen::VectorXd> goals = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, -1.0),
                                              Eigen::Vector2d(2.0, 0.5)};
  const std::vector<Eigen::VectorXd> q = {
      Eigen::Vector2d(0.5, 0.0),     // 0: position off
      Eigen::Vector2d(0.05, 0.05),   // 1: velocity off
      Eigen::Vector2d(0.1, 0.0),     // 2: position exactly on the tolerance: not reached
      Eigen::Vector2d(0.0, 0.0),     // 3: velocity exactly on the tolerance: not reached
      Eigen::Vector2d(0.05, -0.05),  // 4: both inside: switch to g1
      Eigen::Vector2d(0.05, -0.05),  // 5: far from g1
      Eigen::Vector2d(1.05, -0.95),  // 6: both inside: switch to g2
      Eigen::Vector2d(2.0, 0.5),     // 7: at the last goal
      Eigen::Vector2d(5.0, 5.0),     // 8
      Eigen::Vector2d(2.0, 0.5)};    // 9 (evaluated only)
  const std::vector<Eigen::VectorXd> qdot = {
      Eigen::Vector2d(0.0, 0.0),  Eigen::Vector2d(0.3, 0.0), Eigen::Vector2d(0.0, 0.0),  Eigen::Vector2d(0.0, -0.2),
      Eigen::Vector2d(0.1, -0.1), Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.19, 0.0), Eigen::Vector2d(0.0, 0.0),
      Eigen::Vector2d(0.0, 0.0),  Eigen::Vector2d(0.0, 0.0)};

  const Trace hold = RunScripted(TwoJointParams(goals), q, qdot);
  EXPECT_EQ(hold.goal_index, (std::vector<int>{0, 0, 0, 0, 0, 1, 1, 2, 2, 2}));
  for (std::size_t k = 0; k < hold.goal.size(); ++k) EXPECT_EQ(hold.goal[k], goals[hold.goal_index[k]]) << k;
  EXPECT_EQ(hold.switches, 2);
  EXPECT_EQ(hold.timeouts, 0);
  EXPECT_EQ(hold.completed, 1);

  LqrPolicySequencer::Params cycle_params = TwoJointParams(goals);
  cycle_params.after_last_goal = LqrPolicySequencer::AfterLastGoal::kCycle;
  const Trace cycle = RunScripted(cycle_params, q, qdot);
  EXPECT_EQ(cycle.goal_index, (std::vector<int>{0, 0, 0, 0, 0, 1, 1, 2, 0, 0}));
  EXPECT_EQ(cycle.switches, 3);
  EXPECT_EQ(cycle.completed, 1);
}

TEST(LqrPolicySequencerTest, TimeoutSwitchesAfterTheTimeoutAndIsCounted) {
  LqrPolicySequencer::Params params = TwoJointParams({Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, 1.0)});
  params.timeout_sec = 0.05;  // 5 updates of 0.01 s
  params.after_last_goal = LqrPolicySequencer::AfterLastGoal::kCycle;
  const std::vector<Eigen::VectorXd> far(13, Eigen::Vector2d(3.0, 3.0)), still(13, Eigen::Vector2d::Zero());
  const Trace cycle = RunScripted(params, far, still);
  EXPECT_EQ(cycle.goal_index, (std::vector<int>{0, 0, 0, 0, 0, 1, 1, 1, 1, 1, 0, 0, 0}));
  EXPECT_EQ(cycle.timeouts, 2);
  EXPECT_EQ(cycle.switches, 2);
  EXPECT_EQ(cycle.completed, 1);
  EXPECT_EQ(LqrPolicySequencer(params).timeout_updates(), 5);

  params.after_last_goal = LqrPolicySequencer::AfterLastGoal::kHold;  // the last goal times out once, then holds
  const Trace hold = RunScripted(params, far, still);
  EXPECT_EQ(hold.goal_index.back(), 1);
  EXPECT_EQ(hold.timeouts, 2);
  EXPECT_EQ(hold.switches, 1);
  EXPECT_EQ(hold.completed, 1);
}

TEST(LqrPolicySequencerTest, NonFiniteSampleHoldsThePreviousCommandAndIsCounted) {
  LqrPolicySequencer::Params params = TwoJointParams({Eigen::Vector2d(0.0, 0.0)});
  std::vector<Eigen::VectorXd> q, qdot;
  for (int k = 0; k < 9; ++k) {
    q.push_back(Eigen::Vector2d(1.0 - 0.1 * k, 0.5));
    qdot.push_back(Eigen::Vector2d(0.1 * k, -0.2));
  }
  q[0][1] = kNaN;     // before any command: holds zero
  q[3][0] = kNaN;     // holds the command of tick 2
  qdot[5][1] = kInf;  // holds the command of tick 4
  qdot[6][0] = kNaN;  // and again
  const Trace trace = RunScripted(params, q, qdot);
  for (const Eigen::VectorXd& command : trace.qdd_desired) ASSERT_TRUE(command.allFinite());
  EXPECT_EQ(trace.qdd_desired[0], Eigen::Vector2d::Zero());
  EXPECT_EQ(trace.qdd_desired[3], trace.qdd_desired[2]);
  EXPECT_EQ(trace.qdd_desired[5], trace.qdd_desired[4]);
  EXPECT_EQ(trace.qdd_desired[6], trace.qdd_desired[4]);
  const Eigen::Vector2d expected_tick_7 = -4.0 * (q[7] + qdot[7]);  // K = [4, 4], goal 0: valid samples use the law
  EXPECT_LT((trace.qdd_desired[7] - expected_tick_7).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_EQ(trace.rejected, 4);
}

TEST(LqrPolicySequencerTest, ClosedLoopDoubleIntegratorConvergesThroughTheSequence) {
  const std::vector<Eigen::VectorXd> goals = {Eigen::Vector2d(0.5, -0.3), Eigen::Vector2d(-0.4, 0.8),
                                              Eigen::Vector2d(1.0, 0.2)};
  LqrPolicySequencer::Params params = TwoJointParams(goals);
  params.max_acceleration = Eigen::Vector2d(4.0, 2.0);
  params.position_tolerance = 0.01;
  params.velocity_tolerance = 0.02;
  params.timeout_sec = 20.0;
  params.after_last_goal = LqrPolicySequencer::AfterLastGoal::kCycle;
  DiagramBuilder builder;
  auto& plant = builder.Add<testing::DiscreteDoubleIntegrator>("plant", Eigen::Vector2d::Zero(), kDt);
  auto& sequencer = builder.Add<LqrPolicySequencer>("sequencer", params);
  builder.Connect(plant.output("q"), sequencer.input("q"));
  builder.Connect(plant.output("qdot"), sequencer.input("qdot"));
  builder.Connect(sequencer.output("qdd_desired"), plant.input("qdd"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  struct Row {
    Eigen::VectorXd q, qdot, qdd;
    int goal_index;
  };
  std::vector<Row> rows;
  simulator.AddMonitor([&](const Context& c) {
    rows.push_back({c.output(plant.output("q")), c.output(plant.output("qdot")),
                    c.output(sequencer.output("qdd_desired")),
                    static_cast<int>(c.output(sequencer.output("goal_index"))[0])});
  });
  simulator.Initialize();
  while (sequencer.Switches(simulator.context()) < 3 && simulator.context().time_sec() < 60.0) simulator.Step();
  const Context& context = simulator.context();
  EXPECT_EQ(sequencer.Switches(context), 3);  // through every goal and back to the first
  EXPECT_EQ(sequencer.Timeouts(context), 0);
  EXPECT_EQ(sequencer.CompletedSequences(context), 1);
  EXPECT_EQ(sequencer.GoalIndex(context), 0);
  // The goal changes after tick k exactly when tick k's state is inside both tolerances of its goal.
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    const Eigen::VectorXd& goal = goals[rows[k].goal_index];
    const bool inside = (rows[k].q - goal).cwiseAbs().maxCoeff() < 0.01 && rows[k].qdot.cwiseAbs().maxCoeff() < 0.02;
    EXPECT_EQ(rows[k + 1].goal_index != rows[k].goal_index, inside) << "tick " << k;
    EXPECT_LE(std::abs(rows[k].qdd[0]), 4.0);
    EXPECT_LE(std::abs(rows[k].qdd[1]), 2.0);
  }
}

TEST(LqrPolicySequencerTest, PortsAndFeedthrough) {
  const LqrPolicySequencer sequencer(TwoJointParams({Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones()}));
  EXPECT_EQ(sequencer.num_joints(), 2);
  EXPECT_EQ(sequencer.num_goals(), 2);
  ASSERT_EQ(sequencer.num_inputs(), 2);
  EXPECT_EQ(sequencer.input_name(0), "q");
  EXPECT_EQ(sequencer.input_name(1), "qdot");
  ASSERT_EQ(sequencer.num_outputs(), 3);
  EXPECT_EQ(sequencer.output_name(0), "qdd_desired");
  EXPECT_EQ(sequencer.output_dependencies(0), (std::vector<int>{0, 1}));
  EXPECT_EQ(sequencer.output_name(1), "goal");
  EXPECT_TRUE(sequencer.output_dependencies(1).empty());
  EXPECT_EQ(sequencer.output_name(2), "goal_index");
  EXPECT_TRUE(sequencer.output_dependencies(2).empty());
  EXPECT_EQ(sequencer.Goal(1), Eigen::Vector2d::Ones());
  EXPECT_THROW(sequencer.Goal(2), std::out_of_range);
  EXPECT_THROW(sequencer.Gain(-1), std::out_of_range);
  EXPECT_EQ(LqrPolicySequencer::Params().after_last_goal, LqrPolicySequencer::AfterLastGoal::kHold);
}

TEST(LqrPolicySequencerTest, ConstructorErrorsNameTheFieldAndRange) {
  using Params = LqrPolicySequencer::Params;
  const Params valid = TwoJointParams({Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones()});
  EXPECT_NO_THROW(LqrPolicySequencer sequencer(valid));
  const auto with = [&](auto change) {
    Params params = valid;
    change(params);
    return params;
  };
  EXPECT_THROWS_MESSAGE(LqrPolicySequencer(with([](Params& p) { p.goals.clear(); })), std::invalid_argument,
                        "LqrPolicySequencer", "goals", "at least one");
  EXPECT_THROWS_MESSAGE(LqrPolicySequencer(with([](Params& p) { p.goals.push_back(Eigen::Vector3d::Zero()); })),
                        std::invalid_argument, "goals[2] has 3 values, expected 2");
  EXPECT_THROWS_MESSAGE(LqrPolicySequencer(with([](Params& p) { p.goals[1][0] = kNaN; })), std::invalid_argument,
                        "goals[1] must be finite");
  EXPECT_THROWS_MESSAGE(LqrPolicySequencer(with([](Params& p) { p.position_weight = Eigen::Vector2d(1.0, 0.0); })),
                        std::invalid_argument, "position_weight[1]", "> 0");
  EXPECT_THROWS_MESSAGE(LqrPolicySequencer(with([](Params& p) { p.position_weight = Eigen::Vector3d::Ones(); })),
                        std::invalid_argument, "position_weight", "1 (shared) or 2 (per joint)", "got 3");
  EXPECT_THROWS_MESSAGE(LqrPolicySequencer(with([](Params& p) { p.velocity_weight[0] = -1.0; })), std::invalid_argument,
                        "velocity_weight", ">= 0");
  EXPECT_THROWS_MESSAGE(LqrPolicySequencer(with([](Params& p) { p.effort_weight[0] = kInf; })), std::invalid_argument,
                        "effort_weight", "finite and > 0");
  EXPECT_THROWS_MESSAGE(LqrPolicySequencer(with([](Params& p) { p.max_acceleration[0] = 0.0; })), std::invalid_argument,
                        "max_acceleration", "> 0");
  EXPECT_THROWS_MESSAGE(LqrPolicySequencer(with([](Params& p) { p.max_acceleration[0] = kNaN; })),
                        std::invalid_argument, "max_acceleration", "> 0");
  EXPECT_THROWS_MESSAGE(LqrPolicySequencer(with([](Params& p) { p.position_tolerance = 0.0; })), std::invalid_argument,
                        "position_tolerance", "> 0");
  EXPECT_THROWS_MESSAGE(LqrPolicySequencer(with([](Params& p) { p.velocity_tolerance = kNaN; })), std::invalid_argument,
                        "velocity_tolerance", "finite and > 0");
  EXPECT_THROWS_MESSAGE(LqrPolicySequencer(with([](Params& p) { p.period_sec = -0.01; })), std::invalid_argument,
                        "period_sec", "> 0");
  EXPECT_THROWS_MESSAGE(LqrPolicySequencer(with([](Params& p) { p.timeout_sec = 0.001; })), std::invalid_argument,
                        "timeout_sec", ">= period_sec");
  EXPECT_THROWS_MESSAGE(LqrPolicySequencer(with([](Params& p) { p.timeout_sec = kInf; })), std::invalid_argument,
                        "timeout_sec", "finite");
  // DiagramBuilder::Add names the instance and keeps the type.
  DiagramBuilder builder;
  EXPECT_THROWS_MESSAGE(builder.Add<LqrPolicySequencer>("policy", with([](Params& p) { p.period_sec = 0.0; })),
                        std::invalid_argument, "block 'policy'", "period_sec");
}

TEST(LqrPolicySequencerTest, TicksDoNotAllocate) {
  // A script that reaches goals, times out and sends non-finite samples, cycling through two goals.
  constexpr int kTicks = 400;
  std::vector<Eigen::VectorXd> q, qdot;
  for (int k = 0; k <= kTicks; ++k) {
    const bool at_goal = k % 7 == 0;
    q.push_back(at_goal ? Eigen::VectorXd::Zero(3) : Eigen::VectorXd::Constant(3, 0.5));
    qdot.push_back(k % 11 == 0 ? Eigen::VectorXd::Constant(3, kNaN) : Eigen::VectorXd::Zero(3));
  }
  LqrPolicySequencer::Params params = TwoJointParams({Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
  params.max_acceleration = Eigen::VectorXd::Constant(1, 1.0);
  params.timeout_sec = 0.05;
  params.after_last_goal = LqrPolicySequencer::AfterLastGoal::kCycle;
  DiagramBuilder builder;
  auto& script = builder.Add<ScriptedJointState>("script", q, qdot);
  auto& sequencer = builder.Add<LqrPolicySequencer>("sequencer", params);
  builder.Connect(script.output("q"), sequencer.input("q"));
  builder.Connect(script.output("qdot"), sequencer.input("qdot"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  simulator.Initialize();
  for (int k = 0; k < 10; ++k) simulator.Step();
  std::int64_t allocations = 0;
  {
    idlearn::testing::ScopedAllocationCounter counter;
    for (int k = 10; k < kTicks; ++k) simulator.Step();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0) << "heap allocations in " << kTicks - 10 << " ticks";
  const Context& context = simulator.context();
  EXPECT_GT(sequencer.Switches(context), sequencer.Timeouts(context));  // some goals reached, ...
  EXPECT_GT(sequencer.Timeouts(context), 0);                            // ... some timed out ...
  EXPECT_GT(sequencer.RejectedSamples(context), 0);                     // ... and some samples rejected
}

}  // namespace
}  // namespace idlearn
