#include "blocks/framework/csv_signal_stream.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <sstream>
#include <stdexcept>
#include <string>

#include "blocks/constant_source.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/signal_logger.h"
#include "blocks/framework/simulator.h"
#include "blocks/offset_adapter.h"

namespace idlearn {
namespace {

TEST(CsvSignalStreamTest, WritesTheTextSignalLoggerWritesForTheSameRun) {
  DiagramBuilder builder;
  auto& desired = builder.Add<ConstantSource>("desired", Eigen::Vector2d(1.0 / 3.0, -2e-7));
  auto& actual = builder.Add<ConstantSource>("actual", Eigen::Vector2d(1e5, 0.0));
  auto& offset = builder.Add<OffsetAdapter>("offset", 2, 0.123456789123, 1.0, 0.001);
  builder.Connect(desired.output("value"), offset.input("qdd_desired"));
  builder.Connect(actual.output("value"), offset.input("qdd_actual"));
  const Diagram diagram = builder.Build();

  std::ostringstream text;
  CsvSignalStream stream(text);
  SignalLogger logger(100);
  stream.AddSignal(offset.output("w"), "w");
  stream.AddSignal(desired.output("value"), "d");
  logger.AddSignal(offset.output("w"), "w");
  logger.AddSignal(desired.output("value"), "d");
  Simulator simulator(diagram);
  simulator.AddMonitor([&](const Context& c) {
    stream.Record(c);
    logger.Record(c);
  });
  simulator.Initialize();
  for (int k = 0; k < 50; ++k) simulator.Step();
  EXPECT_EQ(stream.rows(), 51);
  EXPECT_EQ(text.str(), logger.ToCsv());
  EXPECT_EQ(stream.ColumnNames(), logger.ColumnNames());
  EXPECT_THROW(stream.AddSignal(actual.output("value"), "late"), std::logic_error);
}

TEST(CsvSignalStreamTest, RejectsANullPortAndALabelUsedTwice) {
  DiagramBuilder builder;
  auto& source = builder.Add<ConstantSource>("source", Eigen::Vector2d(1.0, 2.0));
  std::ostringstream text;
  CsvSignalStream stream(text);
  stream.AddSignal(source.output("value"), "x");
  EXPECT_THROW(stream.AddSignal(source.output("value"), "x"), std::invalid_argument);
  EXPECT_THROW(stream.AddSignal(OutputPort{}, "y"), std::invalid_argument);
}

}  // namespace
}  // namespace idlearn
