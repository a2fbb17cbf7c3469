#include "blocks/joint_limit_monitor.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <utility>
#include <vector>

#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "tests/allocation_counter.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

constexpr double kDt = 0.01;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

/// Outputs "q" from a per-tick table (reading no input).
class ScriptedPositions final : public Block {
 public:
  explicit ScriptedPositions(std::vector<Eigen::VectorXd> q) : q_(std::move(q)) {
    DeclareOutputPort(
        "q", static_cast<int>(q_.front().size()),
        [this](const BlockContext& c, VectorView out) { out = q_.at(c.tick()); }, DependsOn::Nothing());
  }

 private:
  std::vector<Eigen::VectorXd> q_;
};

struct MonitorRun {
  std::vector<double> violations_output;  // per tick
  std::int64_t violation_ticks = 0;
  Eigen::VectorXd joint_violations;
  std::int64_t allocations_after_first_step = 0;
};

/// Rows 0..K of `q`, K steps (updates at ticks 0..K-1).
MonitorRun RunMonitor(const std::vector<Eigen::VectorXd>& q, const Eigen::VectorXd& lower,
                      const Eigen::VectorXd& upper) {
  DiagramBuilder builder;
  auto& script = builder.Add<ScriptedPositions>("script", q);
  auto& monitor = builder.Add<JointLimitMonitor>("limits", lower, upper, kDt);
  builder.Connect(script.output("q"), monitor.input("q"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  MonitorRun run;
  run.violations_output.reserve(q.size());
  simulator.AddMonitor(
      [&](const Context& c) { run.violations_output.push_back(c.output(monitor.output("violations"))[0]); });
  simulator.Initialize();
  simulator.Step();
  {
    idlearn::testing::ScopedAllocationCounter counter;
    for (std::size_t k = 1; k + 1 < q.size(); ++k) simulator.Step();
    run.allocations_after_first_step = counter.count();
  }
  run.violation_ticks = monitor.ViolationTicks(simulator.context());
  run.joint_violations = monitor.JointViolations(simulator.context());
  return run;
}

TEST(JointLimitMonitorTest, CountsTicksAndPerJointViolations) {
  const Eigen::Vector3d lower(-1.0, -2.0, 0.0), upper(1.0, 2.0, 0.5);
  const std::vector<Eigen::VectorXd> q = {Eigen::Vector3d(0.0, 0.0, 0.25),   // 0: inside
                                          Eigen::Vector3d(1.0, -2.0, 0.5),   // 1: on the limits: inside
                                          Eigen::Vector3d(1.01, 0.0, 0.25),  // 2: joint 0 above
                                          Eigen::Vector3d(-1.5, 2.5, -0.1),  // 3: all three outside
                                          Eigen::Vector3d(0.0, 0.0, 0.25),   // 4: inside
                                          Eigen::Vector3d(0.0, kNaN, 0.25),  // 5: non-finite joint 1 counts
                                          Eigen::Vector3d(0.0, 0.0, 0.6),    // 6: joint 2 above
                                          Eigen::Vector3d(5.0, 5.0, 5.0)};   // 7: evaluated only, never counted
  const MonitorRun run = RunMonitor(q, lower, upper);
  EXPECT_EQ(run.violation_ticks, 4);
  EXPECT_EQ(run.joint_violations, Eigen::Vector3d(2.0, 2.0, 2.0));
  // The output at tick k counts ticks 0..k-1.
  EXPECT_EQ(run.violations_output, (std::vector<double>{0, 0, 0, 1, 2, 2, 3, 4}));
  EXPECT_EQ(run.allocations_after_first_step, 0);
}

TEST(JointLimitMonitorTest, PortsAndFeedthrough) {
  const JointLimitMonitor monitor(Eigen::Vector2d(-1.0, -1.0), Eigen::Vector2d(1.0, 1.0), kDt);
  EXPECT_EQ(monitor.num_joints(), 2);
  ASSERT_EQ(monitor.num_inputs(), 1);
  EXPECT_EQ(monitor.input_name(0), "q");
  EXPECT_EQ(monitor.input_size(0), 2);
  ASSERT_EQ(monitor.num_outputs(), 1);
  EXPECT_EQ(monitor.output_name(0), "violations");
  EXPECT_EQ(monitor.output_size(0), 1);
  EXPECT_TRUE(monitor.output_dependencies(0).empty());
  ASSERT_EQ(monitor.num_discrete_states(), 2);
  EXPECT_EQ(monitor.discrete_state_name(0), "violation_ticks");
  EXPECT_EQ(monitor.discrete_state_name(1), "joint_violations");
}

TEST(JointLimitMonitorTest, ConstructorErrorsNameTheArgumentAndRange) {
  const Eigen::Vector2d lower(-1.0, -1.0), upper(1.0, 1.0);
  EXPECT_THROWS_MESSAGE(JointLimitMonitor(Eigen::VectorXd(), Eigen::VectorXd(), kDt), std::invalid_argument,
                        "JointLimitMonitor", "lower", ">= 1");
  EXPECT_THROWS_MESSAGE(JointLimitMonitor(lower, Eigen::Vector3d::Ones(), kDt), std::invalid_argument,
                        "upper must have as many values as lower (2)", "got 3");
  EXPECT_THROWS_MESSAGE(JointLimitMonitor(lower, Eigen::Vector2d(1.0, -1.0), kDt), std::invalid_argument,
                        "lower[1] must be < upper[1]");
  EXPECT_THROWS_MESSAGE(JointLimitMonitor(Eigen::Vector2d(kNaN, -1.0), upper, kDt), std::invalid_argument, "lower[0]",
                        "finite");
  EXPECT_THROWS_MESSAGE(JointLimitMonitor(lower, upper, 0.0), std::invalid_argument, "period_sec", "> 0");
}

}  // namespace
}  // namespace idlearn
