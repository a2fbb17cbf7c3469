#include "blocks/framework/block.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>

#include "blocks/constant_source.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

/// Declares an input port twice.
class TwiceDeclaredInput final : public Block {
 public:
  TwiceDeclaredInput() {
    DeclareInputPort("u", 1);
    DeclareInputPort("u", 1);
  }
};

/// Rejects a negative gain in its constructor.
class CheckedGain final : public Block {
 public:
  explicit CheckedGain(double gain) {
    if (gain < 0.0) throw std::invalid_argument("gain must be >= 0, got " + std::to_string(gain));
    DeclareOutputPort(
        "y", 1, [gain](const BlockContext&, VectorView y) { y[0] = gain; }, DependsOn::Nothing());
  }
};

/// A block with a member calculator, and one that binds that calculator although it is another class.
class Source final : public Block {
 public:
  Source() { DeclareOutputPort("y", 1, &Source::Calc, DependsOn::Nothing()); }
  void Calc(const BlockContext&, VectorView y) const { y[0] = 1.0; }
};
class Impostor final : public Block {
 public:
  Impostor() {
    // Compiles (Source is a Block), but `this` is not a Source: caught at declaration.
    DeclareOutputPort("y", 1, &Source::Calc, DependsOn::Nothing());
  }
};

/// Continuous state without DeclareTimeDerivatives().
class ForgetfulPlant final : public Block {
 public:
  ForgetfulPlant() {
    DeclareContinuousState(Eigen::Vector2d(1.0, 2.0));
    DeclareOutputPort(
        "x", 2, [](const BlockContext& c, VectorView x) { x = c.continuous_state(); }, DependsOn::Nothing());
  }
};

/// Two discrete states; its update reads the state whose index it was given.
class TwoStates final : public Block {
 public:
  explicit TwoStates(DiscreteStateIndex read = DiscreteStateIndex{0}) : read_(read) {
    first_ = DeclareDiscreteState("first", Eigen::VectorXd::Zero(1));
    second_ = DeclareDiscreteState("second", Eigen::VectorXd::Zero(2));
    DeclarePeriodicUpdate(0.01, [this](const BlockContext& c, DiscreteValues& next) {
      next.get(first_)[0] = c.discrete_state(read_)[0] + 1.0;
    });
  }
  DiscreteStateIndex first() const { return first_; }

 private:
  DiscreteStateIndex read_, first_, second_;
};

TEST(BlockTest, DeclareErrorsNameTheBlockClassAndTheInstance) {
  // Constructed on its own, the error names the class.
  EXPECT_THROWS_MESSAGE(TwiceDeclaredInput(), std::logic_error, "TwiceDeclaredInput", "input port 'u'",
                        "declared twice");
  // Added to a builder, it names the instance too.
  DiagramBuilder builder;
  EXPECT_THROWS_MESSAGE(builder.Add<TwiceDeclaredInput>("mixer"), std::logic_error, "block 'mixer'",
                        "TwiceDeclaredInput", "input port 'u'");
}

TEST(BlockTest, ConstructorErrorsNameTheInstanceAndKeepTheirType) {
  DiagramBuilder builder;
  EXPECT_THROWS_MESSAGE(builder.Add<CheckedGain>("amplifier", -2.0), std::invalid_argument, "block 'amplifier'",
                        "gain must be >= 0");
  EXPECT_THROWS_MESSAGE(builder.Add<ConstantSource>("empty_source", Eigen::VectorXd()), std::invalid_argument,
                        "block 'empty_source'");
  // Nothing was added: a valid block still builds alone.
  builder.Add<CheckedGain>("amplifier", 2.0);
  EXPECT_NO_THROW(builder.Build());
}

TEST(BlockTest, ACalculatorOfAnotherBlockClassIsCaughtAtDeclaration) {
  EXPECT_NO_THROW(Source());
  EXPECT_THROWS_MESSAGE(Impostor(), std::logic_error, "Impostor", "DeclareOutputPort('y')", "Source");
}

TEST(BlockTest, ContinuousStateWithoutTimeDerivativesIsReportedByBuild) {
  DiagramBuilder builder;
  builder.Add<ForgetfulPlant>("plant");
  EXPECT_THROWS_MESSAGE(builder.Build(), std::logic_error, "block 'plant'", "ForgetfulPlant", "2 continuous state",
                        "DeclareTimeDerivatives");
}

TEST(BlockTest, AWrongDiscreteStateIndexNamesTheBlockAndItsStates) {
  // From block code: an index the block never declared.
  {
    DiagramBuilder builder;
    builder.Add<TwoStates>("holder", DiscreteStateIndex{5});
    const Diagram diagram = builder.Build();
    Simulator simulator(diagram);
    simulator.Initialize();
    EXPECT_THROWS_MESSAGE(simulator.Step(), std::out_of_range, "block 'holder'", "TwoStates", "no discrete state #5",
                          "first (#0)", "second (#1)");
  }
  // From user code: an index of another block.
  DiagramBuilder builder;
  auto& holder = builder.Add<TwoStates>("holder");
  auto& source = builder.Add<ConstantSource>("source", Eigen::VectorXd::Ones(1));
  const Diagram diagram = builder.Build();
  const auto context = diagram.CreateContext();
  EXPECT_EQ(context->discrete_state(holder, holder.first()).size(), 1);
  EXPECT_THROWS_MESSAGE(context->discrete_state(source, holder.first()), std::out_of_range, "block 'source'",
                        "ConstantSource", "no discrete state #0", "(none)");
  EXPECT_THROWS_MESSAGE(context->SetDiscreteState(holder, DiscreteStateIndex{2}, Eigen::VectorXd::Zero(1)),
                        std::out_of_range, "block 'holder'", "#2");
}

// Block code sees a Context through BlockContext, and user code through Context's public API; the raw
// arrays are reachable from neither.
template <class T, class = void>
struct HasRawSignals : std::false_type {};
template <class T>
struct HasRawSignals<T, std::void_t<decltype(std::declval<T&>().signals())>> : std::true_type {};
template <class T, class = void>
struct HasRawDiscrete : std::false_type {};
template <class T>
struct HasRawDiscrete<T, std::void_t<decltype(std::declval<T&>().next_discrete())>> : std::true_type {};
template <class T, class = void>
struct HasRawWorkspace : std::false_type {};
template <class T>
struct HasRawWorkspace<T, std::void_t<decltype(std::declval<T&>().workspace(0))>> : std::true_type {};
template <class T, class = void>
struct HasPublicTick : std::false_type {};
template <class T>
struct HasPublicTick<T, std::void_t<decltype(std::declval<T&>().tick())>> : std::true_type {};

TEST(BlockTest, ContextRawStorageIsNotReachableFromBlockCode) {
  static_assert(!HasRawSignals<Context>::value, "Context::signals() must not be public");
  static_assert(!HasRawDiscrete<Context>::value, "Context::next_discrete() must not be public");
  static_assert(!HasRawWorkspace<Context>::value, "Context::workspace() must not be public");
  // The detector does see public members (so the assertions above are not vacuous).
  static_assert(HasPublicTick<Context>::value, "Context::tick() is public");
  static_assert(HasPublicTick<BlockContext>::value, "BlockContext::tick() is public");
  SUCCEED();
}

}  // namespace
}  // namespace idlearn
