#include "blocks/constant_source.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <vector>

#include "blocks/adder.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

TEST(ConstantSourceTest, OutputIsTheValueInABuiltDiagram) {
  Eigen::VectorXd value(3);
  value << 1.5, -2.0, 0.25;
  DiagramBuilder builder;
  auto& source = builder.Add<ConstantSource>("setpoint", value);
  value.setZero();  // the block keeps its own copy
  const Diagram diagram = builder.Build();
  auto context = diagram.CreateContext();
  for (std::int64_t tick = 0; tick < 3; ++tick) {
    context->SetTick(tick, 0.1 * static_cast<double>(tick));
    diagram.EvaluateOutputs(*context);
    EXPECT_EQ(context->output(source.output("value")), Eigen::Vector3d(1.5, -2.0, 0.25));
  }
}

TEST(ConstantSourceTest, PortsAndState) {
  const ConstantSource source(Eigen::Vector2d(3.0, 4.0));
  EXPECT_EQ(source.num_inputs(), 0);
  ASSERT_EQ(source.num_outputs(), 1);
  EXPECT_EQ(source.output_name(0), "value");
  EXPECT_EQ(source.output_size(0), 2);
  EXPECT_TRUE(source.output_dependencies(0).empty());
  EXPECT_EQ(source.num_discrete_states(), 0);
  EXPECT_EQ(source.continuous_state_size(), 0);
  EXPECT_FALSE(source.has_periodic_update());
}

TEST(ConstantSourceTest, EmptyOrNonFiniteValueThrowsNamingTheClass) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Eigen::VectorXd& bad : std::vector<Eigen::VectorXd>{
           Eigen::VectorXd(), Eigen::Vector2d(1.0, nan), Eigen::Vector2d(inf, 0.0), Eigen::Vector3d(0.0, 0.0, -inf)}) {
    EXPECT_THROWS_MESSAGE(const ConstantSource source(bad), std::invalid_argument, "ConstantSource")
        << "value (" << bad.transpose() << ")";
  }
}

TEST(ConstantSourceTest, FeedsAnAdderWithoutAnAlgebraicLoop) {
  // The source reads no input, so it can drive a direct-feedthrough block (and close any loop) freely.
  DiagramBuilder builder;
  auto& a = builder.Add<ConstantSource>("a", Eigen::Vector2d(1.0, 2.0));
  auto& b = builder.Add<ConstantSource>("b", Eigen::Vector2d(10.0, -20.0));
  auto& sum = builder.Add<Adder>("sum", 2, 2);
  builder.Connect(a.output("value"), sum.input("u0"));
  builder.Connect(b.output("value"), sum.input("u1"));
  const Diagram diagram = builder.Build();
  auto context = diagram.CreateContext();
  diagram.EvaluateOutputs(*context);
  EXPECT_EQ(context->output(sum.output("sum")), Eigen::Vector2d(11.0, -18.0));
}

}  // namespace
}  // namespace idlearn
