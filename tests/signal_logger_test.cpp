#include "blocks/framework/signal_logger.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <memory>
#include <new>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "tests/allocation_counter.h"

namespace idlearn {
namespace {

constexpr double kDt = 0.01;

/// Outputs "a" = (k, -k / 3) and "b" = (k^2 + 0.5) at tick k, and counts ticks with a periodic update.
class TickSignals final : public Block {
 public:
  TickSignals() {
    DeclareOutputPort(
        "a", 2,
        [](const BlockContext& c, VectorView out) {
          out << static_cast<double>(c.tick()), -static_cast<double>(c.tick()) / 3.0;
        },
        DependsOn::Nothing());
    DeclareOutputPort(
        "b", 1, [](const BlockContext& c, VectorView out) { out[0] = static_cast<double>(c.tick() * c.tick()) + 0.5; },
        DependsOn::Nothing());
    const DiscreteStateIndex count = DeclareDiscreteState("count", Eigen::VectorXd::Zero(1));
    DeclarePeriodicUpdate(kDt, [count](const BlockContext& c, DiscreteValues& next) {
      next.get(count)[0] = c.discrete_state(count)[0] + 1.0;
    });
  }
};

struct Rig {
  Rig() {
    DiagramBuilder builder;
    block = &builder.Add<TickSignals>("signals");
    diagram = std::make_unique<Diagram>(builder.Build());
  }
  const TickSignals* block;
  std::unique_ptr<Diagram> diagram;
};

/// Runs `ticks` ticks recording into `log` from a monitor (ticks 0..`ticks`: the final one included).
void RunInto(const Rig& rig, SignalLogger& log, int ticks) {
  Simulator simulator(*rig.diagram);
  simulator.AddMonitor([&log](const Context& context) { log.Record(context); });
  simulator.Initialize();
  for (int k = 0; k < ticks; ++k) simulator.Step();
}

TEST(SignalLoggerTest, RecordsTimeAndEverySignalPerTick) {
  Rig rig;
  SignalLogger log(10);
  log.AddSignal(rig.block->output("a"), "a");
  log.AddSignal(rig.block->output("b"), "b");
  RunInto(rig, log, 6);
  ASSERT_EQ(log.rows(), 7);
  EXPECT_EQ(log.dropped(), 0);
  ASSERT_EQ(log.data().cols(), 4);
  EXPECT_EQ(log.ColumnOf("a"), 1);
  EXPECT_EQ(log.ColumnOf("b"), 3);
  for (int k = 0; k <= 6; ++k) {
    EXPECT_EQ(log.data()(k, 0), k * kDt);
    EXPECT_EQ(log.data()(k, 1), k);
    EXPECT_EQ(log.data()(k, 2), -k / 3.0);
    EXPECT_EQ(log.data()(k, 3), k * k + 0.5);
  }
  const auto a = log.Signal("a");
  ASSERT_EQ(a.rows(), 7);
  ASSERT_EQ(a.cols(), 2);
  EXPECT_EQ(a(4, 0), 4.0);
  EXPECT_EQ(a(4, 1), -4.0 / 3.0);
  const auto b = log.Signal("b");
  ASSERT_EQ(b.cols(), 1);
  EXPECT_EQ(b(5, 0), 25.5);
  EXPECT_THROW(log.ColumnOf("c"), std::invalid_argument);
  EXPECT_THROW(log.Signal("c"), std::invalid_argument);
}

TEST(SignalLoggerTest, RowsBeyondTheCapacityAreDroppedAndCounted) {
  Rig rig;
  SignalLogger log(5);
  log.AddSignal(rig.block->output("b"), "b");
  RunInto(rig, log, 8);  // 9 records
  EXPECT_EQ(log.rows(), 5);
  EXPECT_EQ(log.dropped(), 4);
  EXPECT_EQ(log.data().rows(), 5);
  EXPECT_EQ(log.data()(4, 1), 16.5);  // the first rows are kept
}

TEST(SignalLoggerTest, CsvHasAHeaderAndOneRowPerRecord) {
  Rig rig;
  SignalLogger log(10);
  log.AddSignal(rig.block->output("a"), "joint");
  log.AddSignal(rig.block->output("b"), "b");
  RunInto(rig, log, 4);
  EXPECT_EQ(log.ColumnNames(), (std::vector<std::string>{"time_sec", "joint[0]", "joint[1]", "b[0]"}));
  std::istringstream csv(log.ToCsv());
  std::string line;
  ASSERT_TRUE(std::getline(csv, line));
  EXPECT_EQ(line, "time_sec,joint[0],joint[1],b[0]");
  int row = 0;
  while (std::getline(csv, line)) {
    std::vector<double> values;
    std::istringstream fields(line);
    std::string field;
    while (std::getline(fields, field, ',')) values.push_back(std::stod(field));
    ASSERT_EQ(values.size(), 4u) << line;
    const std::vector<double> expected = {row * kDt, static_cast<double>(row), -row / 3.0, row * row + 0.5};
    for (int c = 0; c < 4; ++c) {
      EXPECT_NEAR(values[c], expected[c], 1e-9 * std::max(1.0, std::abs(expected[c]))) << line;
    }
    ++row;
  }
  EXPECT_EQ(row, 5);  // ticks 0..4
}

TEST(SignalLoggerTest, EmptyLogHasOnlyTheHeader) {
  SignalLogger log(3);
  EXPECT_EQ(log.ToCsv(), "time_sec\n");
  EXPECT_EQ(log.rows(), 0);
  EXPECT_EQ(log.data().rows(), 0);
}

TEST(SignalLoggerTest, RecordDoesNotAllocate) {
  Rig rig;
  SignalLogger log(100);
  log.AddSignal(rig.block->output("a"), "a");
  log.AddSignal(rig.block->output("b"), "b");
  auto context = rig.diagram->CreateContext();
  rig.diagram->EvaluateOutputs(*context);
  std::int64_t allocations = 0;
  {
    idlearn::testing::ScopedAllocationCounter counter;
    for (int k = 0; k < 120; ++k) log.Record(*context);  // 100 rows, then 20 dropped
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(log.rows(), 100);
  EXPECT_EQ(log.dropped(), 20);
}

#if defined(__SANITIZE_ADDRESS__)
#define IDLEARN_TEST_HUGE_ALLOCATIONS 0  // AddressSanitizer reports an allocation this large instead of throwing
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define IDLEARN_TEST_HUGE_ALLOCATIONS 0
#endif
#endif
#ifndef IDLEARN_TEST_HUGE_ALLOCATIONS
#define IDLEARN_TEST_HUGE_ALLOCATIONS 1
#endif

TEST(SignalLoggerTest, ALogThatDoesNotFitInMemoryThrowsAndLeavesAValidLogBehind) {
#if IDLEARN_TEST_HUGE_ALLOCATIONS
  // 2^31 - 1 rows of 1 + 2 values: 48 GiB, more than any test machine has (the old logger's failed resize left a
  // dangling buffer that its destructor freed a second time).
  Rig rig;
  std::unique_ptr<SignalLogger> log;
  try {
    log = std::make_unique<SignalLogger>(std::numeric_limits<int>::max());
  } catch (const std::bad_alloc&) {
    SUCCEED() << "even the time column did not fit";
    return;
  }
  EXPECT_THROW(log->AddSignal(rig.block->output("a"), "a"), std::bad_alloc);
  EXPECT_EQ(log->rows(), 0);
  log.reset();  // destroys the log: no double free
#else
  GTEST_SKIP() << "AddressSanitizer does not return from an allocation of this size";
#endif
}

TEST(SignalLoggerTest, RejectsMisuse) {
  Rig rig;
  EXPECT_THROW(SignalLogger(0), std::invalid_argument);
  SignalLogger log(4);
  log.AddSignal(rig.block->output("a"), "a");
  EXPECT_THROW(log.AddSignal(rig.block->output("b"), "a"), std::invalid_argument);  // label used twice
  EXPECT_THROW(log.AddSignal(OutputPort{}, "null"), std::invalid_argument);
  auto context = rig.diagram->CreateContext();
  rig.diagram->EvaluateOutputs(*context);
  log.Record(*context);
  EXPECT_THROW(log.AddSignal(rig.block->output("b"), "b"), std::logic_error);  // after recording started
}

}  // namespace
}  // namespace idlearn
