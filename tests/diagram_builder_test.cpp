#include "blocks/framework/diagram_builder.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstddef>
#include <initializer_list>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/adder.h"
#include "blocks/constant_source.h"
#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

using ::idlearn::testing::ContainsAll;

std::size_t CountOccurrences(const std::string& text, const std::string& part) {
  std::size_t count = 0;
  for (std::size_t at = text.find(part); at != std::string::npos; at = text.find(part, at + part.size())) ++count;
  return count;
}

/// Which inputs the output of a Relay reads.
enum class Feedthrough { kAll, kNothing, kOtherOnly };

/// Test block: inputs "in" and (optionally) "other"; output "out" = in + other + 1 (kAll), = 0 (kNothing)
/// or = other (kOtherOnly). Appends its name to `log` whenever its output is calculated.
class Relay final : public Block {
 public:
  Relay(int size, Feedthrough feedthrough, bool with_other, std::vector<std::string>* log = nullptr)
      : feedthrough_(feedthrough), with_other_(with_other), log_(log) {
    in_ = DeclareInputPort("in", size);
    if (with_other) other_ = DeclareInputPort("other", size);
    DependsOn depends_on = feedthrough == Feedthrough::kAll       ? DependsOn::AllInputs()
                           : feedthrough == Feedthrough::kNothing ? DependsOn::Nothing()
                                                                  : DependsOn::Inputs({other_});
    DeclareOutputPort("out", size, &Relay::Calc, depends_on);
  }

 private:
  void Calc(const BlockContext& context, VectorView out) const {
    if (log_ != nullptr) log_->push_back(name());
    switch (feedthrough_) {
      case Feedthrough::kAll:
        out = context.input(in_).array() + 1.0;
        if (with_other_) out += context.input(other_);
        break;
      case Feedthrough::kNothing:
        out.setZero();
        break;
      case Feedthrough::kOtherOnly:
        out = context.input(other_);
        break;
    }
  }
  Feedthrough feedthrough_;
  bool with_other_;
  std::vector<std::string>* log_;
  InputPort in_, other_;
};

/// Test sink: one input "in", no outputs.
class Sink final : public Block {
 public:
  explicit Sink(int size) { DeclareInputPort("in", size); }
};

/// Test block with a periodic update of `period_sec` and no ports.
class Periodic final : public Block {
 public:
  explicit Periodic(double period_sec) {
    const DiscreteStateIndex count = DeclareDiscreteState("count", Eigen::VectorXd::Zero(1));
    DeclarePeriodicUpdate(period_sec, [count](const BlockContext& c, DiscreteValues& next) {
      next.get(count)[0] = c.discrete_state(count)[0] + 1.0;
    });
  }
};

TEST(DiagramBuilderTest, OutputOfABlockOfAnotherBuilderIsRejectedNamingBothPorts) {
  DiagramBuilder other;
  auto& foreign = other.Add<ConstantSource>("foreign_source", Eigen::VectorXd::Zero(2));
  DiagramBuilder builder;
  auto& sink = builder.Add<Sink>("sink", 2);
  builder.Connect(foreign.output("value"), sink.input("in"));
  EXPECT_THROWS_MESSAGE(builder.Build(), std::invalid_argument, "foreign_source", "value", "sink", "in", "not added");
}

TEST(DiagramBuilderTest, InputOfABlockOfAnotherBuilderIsRejectedNamingBothPorts) {
  DiagramBuilder other;
  auto& foreign = other.Add<Sink>("foreign_sink", 2);
  DiagramBuilder builder;
  auto& source = builder.Add<ConstantSource>("source", Eigen::VectorXd::Zero(2));
  builder.Connect(source.output("value"), foreign.input("in"));
  EXPECT_THROWS_MESSAGE(builder.Build(), std::invalid_argument, "foreign_sink", "in", "source", "value", "not added");
}

TEST(DiagramBuilderTest, PortOfABlockNeverAddedIsRejected) {
  const auto lone = std::make_unique<ConstantSource>(Eigen::VectorXd::Zero(2));
  DiagramBuilder builder;
  auto& sink = builder.Add<Sink>("sink", 2);
  builder.Connect(lone->output("value"), sink.input("in"));
  EXPECT_THROWS_MESSAGE(builder.Build(), std::invalid_argument, "value", "sink", "in", "not added");
}

TEST(DiagramBuilderTest, NullPortIsRejected) {
  DiagramBuilder builder;
  auto& sink = builder.Add<Sink>("sink", 2);
  builder.Connect(OutputPort{}, sink.input("in"));
  EXPECT_THROWS_MESSAGE(builder.Build(), std::invalid_argument, "null", "sink", "in");
}

TEST(DiagramBuilderTest, SizeMismatchNamesBothPortsAndSizes) {
  DiagramBuilder builder;
  auto& source = builder.Add<ConstantSource>("source", Eigen::VectorXd::Zero(3));
  auto& sink = builder.Add<Sink>("sink", 7);
  builder.Connect(source.output("value"), sink.input("in"));
  EXPECT_THROWS_MESSAGE(builder.Build(), std::invalid_argument, "source.value", "sink.in", "3", "7");
}

TEST(DiagramBuilderTest, InputConnectedTwiceNamesTheInputAndBothSources) {
  DiagramBuilder builder;
  auto& first = builder.Add<ConstantSource>("first", Eigen::VectorXd::Zero(2));
  auto& second = builder.Add<ConstantSource>("second", Eigen::VectorXd::Zero(2));
  auto& sink = builder.Add<Sink>("sink", 2);
  builder.Connect(first.output("value"), sink.input("in"));
  builder.Connect(second.output("value"), sink.input("in"));
  EXPECT_THROWS_MESSAGE(builder.Build(), std::invalid_argument, "sink.in", "first.value", "second.value", "twice");
}

TEST(DiagramBuilderTest, UnconnectedInputIsNamed) {
  DiagramBuilder builder;
  auto& source = builder.Add<ConstantSource>("source", Eigen::VectorXd::Zero(2));
  auto& relay = builder.Add<Relay>("relay", 2, Feedthrough::kAll, true);
  builder.Connect(source.output("value"), relay.input("in"));  // "other" stays open
  EXPECT_THROWS_MESSAGE(builder.Build(), std::invalid_argument, "relay.other", "not connected",
                        testing::Lacks("relay.in'"));
}

TEST(DiagramBuilderTest, DuplicateBlockNameIsNamed) {
  DiagramBuilder builder;
  builder.Add<ConstantSource>("twin", Eigen::VectorXd::Zero(1));
  builder.Add<Sink>("other", 1);
  builder.Add<ConstantSource>("twin", Eigen::VectorXd::Zero(1));
  EXPECT_THROWS_MESSAGE(builder.Build(), std::invalid_argument, "duplicate", "'twin'", "#0", "#2");
}

TEST(DiagramBuilderTest, TwoBlockAlgebraicLoopListsTheCycle) {
  DiagramBuilder builder;
  auto& a = builder.Add<Relay>("alpha", 2, Feedthrough::kAll, false);
  auto& b = builder.Add<Relay>("beta", 2, Feedthrough::kAll, false);
  builder.Connect(a.output("out"), b.input("in"));
  builder.Connect(b.output("out"), a.input("in"));
  EXPECT_THROWS_MESSAGE(builder.Build(), std::logic_error, "algebraic loop", "alpha.in", "alpha.out", "beta.in",
                        "beta.out");
  // Not misreported as one of the wiring errors.
  EXPECT_THROW(
      {
        DiagramBuilder again;
        auto& x = again.Add<Relay>("x", 1, Feedthrough::kAll, false);
        again.Connect(x.output("out"), x.input("in"));
        again.Build();
      },
      std::logic_error);
}

TEST(DiagramBuilderTest, SelfLoopIsAnAlgebraicLoop) {
  DiagramBuilder builder;
  auto& x = builder.Add<Relay>("selfish", 1, Feedthrough::kAll, false);
  builder.Connect(x.output("out"), x.input("in"));
  // Reported as the loop it is (no wiring error names an algebraic loop).
  EXPECT_THROWS_MESSAGE(builder.Build(), std::logic_error, "algebraic loop", "selfish.in", "selfish.out");
}

TEST(DiagramBuilderTest, ThreeBlockAlgebraicLoopListsOnlyTheCycle) {
  DiagramBuilder builder;
  auto& source = builder.Add<ConstantSource>("source", Eigen::VectorXd::Zero(2));
  auto& sum = builder.Add<Adder>("sum", 2, 2);
  auto& b = builder.Add<Relay>("beta", 2, Feedthrough::kAll, false);
  auto& c = builder.Add<Relay>("gamma", 2, Feedthrough::kAll, false);
  builder.Connect(source.output("value"), sum.input("u0"));
  builder.Connect(c.output("out"), sum.input("u1"));
  builder.Connect(sum.output("sum"), b.input("in"));
  builder.Connect(b.output("out"), c.input("in"));
  // The source and the adder's other input are not part of the cycle.
  EXPECT_THROWS_MESSAGE(builder.Build(), std::logic_error, "algebraic loop", "sum.u1", "sum.sum", "beta.in", "beta.out",
                        "gamma.in", "gamma.out", testing::Lacks("source"), testing::Lacks("sum.u0"));
}

TEST(DiagramBuilderTest, LoopThroughAnOutputThatReadsNoInputBuilds) {
  DiagramBuilder builder;
  auto& a = builder.Add<Relay>("stateful", 2, Feedthrough::kNothing, false);
  auto& b = builder.Add<Relay>("feedthrough", 2, Feedthrough::kAll, false);
  builder.Connect(a.output("out"), b.input("in"));
  builder.Connect(b.output("out"), a.input("in"));
  EXPECT_NO_THROW(builder.Build());
}

TEST(DiagramBuilderTest, LoopThroughAnInputTheOutputDoesNotReadBuilds) {
  DiagramBuilder builder;
  auto& source = builder.Add<ConstantSource>("source", Eigen::VectorXd::Constant(2, 4.0));
  auto& a = builder.Add<Relay>("selective", 2, Feedthrough::kOtherOnly, true);
  auto& b = builder.Add<Relay>("feedthrough", 2, Feedthrough::kAll, false);
  builder.Connect(source.output("value"), a.input("other"));
  builder.Connect(a.output("out"), b.input("in"));
  builder.Connect(b.output("out"), a.input("in"));  // "selective.out" does not read "in"
  const Diagram diagram = builder.Build();
  auto context = diagram.CreateContext();
  diagram.EvaluateOutputs(*context);
  EXPECT_EQ(context->output(diagram.GetBlock("feedthrough").output("out")), Eigen::VectorXd::Constant(2, 5.0));
}

TEST(DiagramBuilderTest, LoopThroughTheInputTheOutputDoesReadIsRejected) {
  DiagramBuilder builder;
  auto& source = builder.Add<ConstantSource>("source", Eigen::VectorXd::Zero(2));
  auto& a = builder.Add<Relay>("selective", 2, Feedthrough::kOtherOnly, true);
  auto& b = builder.Add<Relay>("feedthrough", 2, Feedthrough::kAll, false);
  builder.Connect(source.output("value"), a.input("in"));
  builder.Connect(a.output("out"), b.input("in"));
  builder.Connect(b.output("out"), a.input("other"));
  EXPECT_THROWS_MESSAGE(builder.Build(), std::logic_error, "algebraic loop", "selective.other", "selective.out",
                        "feedthrough.in");
}

TEST(DiagramBuilderTest, EvaluationOrderFollowsDependenciesNotInsertionOrder) {
  // Chain source -> first -> second -> third, added in reverse, plus a diamond into an adder.
  std::vector<std::string> log;
  DiagramBuilder builder;
  auto& sum = builder.Add<Adder>("sum", 2, 1);
  auto& third = builder.Add<Relay>("third", 1, Feedthrough::kAll, false, &log);
  auto& second = builder.Add<Relay>("second", 1, Feedthrough::kAll, false, &log);
  auto& first = builder.Add<Relay>("first", 1, Feedthrough::kAll, false, &log);
  auto& source = builder.Add<ConstantSource>("source", Eigen::VectorXd::Constant(1, 10.0));
  builder.Connect(source.output("value"), first.input("in"));
  builder.Connect(first.output("out"), second.input("in"));
  builder.Connect(second.output("out"), third.input("in"));
  builder.Connect(third.output("out"), sum.input("u0"));
  builder.Connect(first.output("out"), sum.input("u1"));
  const Diagram diagram = builder.Build();
  auto context = diagram.CreateContext();
  diagram.EvaluateOutputs(*context);
  // One pass from a zero Context gives the settled values only if every output is calculated after
  // the outputs it reads.
  EXPECT_EQ(log, (std::vector<std::string>{"first", "second", "third"}));
  EXPECT_EQ(context->output(third.output("out"))[0], 13.0);
  EXPECT_EQ(context->output(sum.output("sum"))[0], 13.0 + 11.0);
}

TEST(DiagramBuilderTest, UpdatePeriodsThatAreNotIntegerMultiplesAreRejected) {
  for (const auto& [fast, slow] :
       std::vector<std::pair<double, double>>{{0.002, 0.003}, {0.001, 0.0025}, {0.01, 0.015}}) {
    DiagramBuilder builder;
    builder.Add<Periodic>("fast", fast);
    builder.Add<Periodic>("slow", slow);
    EXPECT_THROWS_MESSAGE(builder.Build(), std::invalid_argument, "'slow'", "integer multiple") << fast << " " << slow;
  }
}

TEST(DiagramBuilderTest, IntegerMultiplePeriodsAreAccepted) {
  DiagramBuilder builder;
  builder.Add<Periodic>("slow", 0.3);
  builder.Add<Periodic>("fast", 0.1);  // 0.3 / 0.1 = 2.9999999999999996 in floating point
  builder.Add<Periodic>("medium", 0.2);
  builder.Add<ConstantSource>("no_update", Eigen::VectorXd::Zero(1));
  const Diagram diagram = builder.Build();
  EXPECT_EQ(diagram.tick_period_sec(), 0.1);
  EXPECT_EQ(diagram.update_period_ticks(0), 3);
  EXPECT_EQ(diagram.update_period_ticks(1), 1);
  EXPECT_EQ(diagram.update_period_ticks(2), 2);
  EXPECT_EQ(diagram.update_period_ticks(3), 0);
}

TEST(DiagramBuilderTest, ToDotHasEveryBlockAndOneEdgePerConnection) {
  DiagramBuilder builder;
  auto& source = builder.Add<ConstantSource>("source_block", Eigen::VectorXd::Zero(2));
  auto& relay = builder.Add<Relay>("relay_block", 2, Feedthrough::kAll, true);
  auto& sum = builder.Add<Adder>("adder_block", 2, 2);
  auto& sink = builder.Add<Sink>("sink_block", 2);
  builder.Add<Periodic>("lonely_block", 0.01);
  builder.Connect(source.output("value"), relay.input("in"));
  builder.Connect(source.output("value"), relay.input("other"));
  builder.Connect(relay.output("out"), sum.input("u0"));
  builder.Connect(source.output("value"), sum.input("u1"));
  builder.Connect(sum.output("sum"), sink.input("in"));
  const Diagram diagram = builder.Build();
  const std::string dot = diagram.ToDot();
  EXPECT_EQ(dot.rfind("digraph", 0), 0u) << dot;
  EXPECT_TRUE(ContainsAll(dot, {"source_block", "relay_block", "adder_block", "sink_block", "lonely_block"}));
  EXPECT_EQ(CountOccurrences(dot, "->"), 5u) << dot;
  // Each connection appears as an edge from the output's record field to the input's.
  const std::string s = "b" + std::to_string(source.index());
  const std::string r = "b" + std::to_string(relay.index());
  const std::string a = "b" + std::to_string(sum.index());
  const std::string k = "b" + std::to_string(sink.index());
  EXPECT_TRUE(ContainsAll(dot, {s + ":o0 -> " + r + ":i0", s + ":o0 -> " + r + ":i1", r + ":o0 -> " + a + ":i0",
                                s + ":o0 -> " + a + ":i1", a + ":o0 -> " + k + ":i0"}))
      << dot;
  EXPECT_EQ(dot.find_last_of('}'), dot.size() - 2) << dot;  // closed graph, trailing newline
}

TEST(DiagramBuilderTest, UnknownPortNameListsTheBlocksPorts) {
  DiagramBuilder builder;
  auto& relay = builder.Add<Relay>("relay", 2, Feedthrough::kAll, true);
  EXPECT_THROWS_MESSAGE(relay.input("nope"), std::invalid_argument, "relay", "nope", "in", "other");
  EXPECT_THROWS_MESSAGE(relay.output("nope"), std::invalid_argument, "relay", "nope", "out");
  auto& sink = builder.Add<Sink>("sink", 2);
  EXPECT_THROWS_MESSAGE(sink.output("nope"), std::invalid_argument, "sink", "nope", "(none)");
}

TEST(DiagramBuilderTest, GetBlockListsTheDiagramsBlocks) {
  DiagramBuilder builder;
  builder.Add<ConstantSource>("first", Eigen::VectorXd::Zero(1));
  builder.Add<Periodic>("second", 0.01);
  const Diagram diagram = builder.Build();
  EXPECT_EQ(diagram.GetBlock("second").name(), "second");
  EXPECT_THROWS_MESSAGE(diagram.GetBlock("third"), std::invalid_argument, "third", "first", "second");
}

}  // namespace
}  // namespace idlearn
