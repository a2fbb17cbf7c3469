#include "blocks/adder.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <memory>
#include <stdexcept>
#include <vector>

#include "blocks/constant_source.h"
#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"

namespace idlearn {
namespace {

/// The adder's output for the given terms, evaluated in a diagram.
Eigen::VectorXd Sum(const std::vector<Eigen::VectorXd>& terms) {
  const int size = static_cast<int>(terms.front().size());
  DiagramBuilder builder;
  auto& adder = builder.Add<Adder>("adder", static_cast<int>(terms.size()), size);
  for (std::size_t i = 0; i < terms.size(); ++i) {
    auto& source = builder.Add<ConstantSource>("term" + std::to_string(i), terms[i]);
    builder.Connect(source.output("value"), adder.input("u" + std::to_string(i)));
  }
  const Diagram diagram = builder.Build();
  auto context = diagram.CreateContext();
  diagram.EvaluateOutputs(*context);
  return context->output(adder.output("sum"));
}

TEST(AdderTest, SumsEveryInput) {
  const Eigen::Vector3d a(1.0, -2.0, 0.5), b(0.25, 4.0, -1.5), c(-3.0, 0.125, 2.0);
  EXPECT_EQ(Sum({a, b, c}), Eigen::Vector3d(1.0 + 0.25 - 3.0, -2.0 + 4.0 + 0.125, 0.5 - 1.5 + 2.0));
  EXPECT_EQ(Sum({a, b}), Eigen::Vector3d(1.25, 2.0, -1.0));
}

TEST(AdderTest, OneInputPassesThrough) {
  const Eigen::Vector2d a(0.1, -0.7);
  EXPECT_EQ(Sum({a}), Eigen::VectorXd(a));
}

TEST(AdderTest, ManyInputsMatchADirectSum) {
  std::vector<Eigen::VectorXd> terms;
  Eigen::VectorXd expected = Eigen::VectorXd::Zero(4);
  for (int i = 0; i < 7; ++i) {
    terms.push_back(Eigen::Vector4d(i, -0.5 * i, i * i, 1.0 / (i + 1)));
    expected += terms.back();
  }
  EXPECT_LT((Sum(terms) - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(AdderTest, PortsAndFeedthrough) {
  const Adder adder(3, 2);
  ASSERT_EQ(adder.num_inputs(), 3);
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(adder.input_name(i), "u" + std::to_string(i));
    EXPECT_EQ(adder.input_size(i), 2);
  }
  ASSERT_EQ(adder.num_outputs(), 1);
  EXPECT_EQ(adder.output_name(0), "sum");
  EXPECT_EQ(adder.output_size(0), 2);
  EXPECT_EQ(adder.output_dependencies(0), (std::vector<int>{0, 1, 2}));
}

TEST(AdderTest, RejectsInvalidSizes) {
  EXPECT_THROW(Adder(0, 2), std::invalid_argument);
  EXPECT_ANY_THROW(Adder(2, 0));
}

}  // namespace
}  // namespace idlearn
