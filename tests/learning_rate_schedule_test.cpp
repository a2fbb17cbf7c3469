#include "blocks/learning_rate_schedule.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <limits>
#include <random>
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
constexpr int kJoints = 2;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

using Signal = std::function<Eigen::Vector2d(std::int64_t)>;

/// Outputs "qdd_desired", "qdd_actual" and "variance" from functions of the tick, reading no input.
class ScriptedResiduals final : public Block {
 public:
  ScriptedResiduals(Signal desired, Signal actual, Signal variance)
      : desired_(std::move(desired)), actual_(std::move(actual)), variance_(std::move(variance)) {
    Declare("qdd_desired", &desired_);
    Declare("qdd_actual", &actual_);
    Declare("variance", &variance_);
  }

 private:
  void Declare(const char* name, const Signal* signal) {
    DeclareOutputPort(
        name, kJoints, [signal](const BlockContext& c, VectorView out) { out = (*signal)(c.tick()); },
        DependsOn::Nothing());
  }
  Signal desired_, actual_, variance_;
};

Signal Constant(double a, double b) {
  return [a, b](std::int64_t) { return Eigen::Vector2d(a, b); };
}

struct ScheduleRun {
  std::vector<Eigen::Vector2d> eta;  // output at tick k (after the updates of ticks < k), fixed size: no allocation
  std::int64_t rejected = 0;
  std::int64_t rises = 0;
  std::int64_t allocations_after_first_step = -1;
};

/// Runs the schedule for `ticks` ticks on the script; with `variance` it reads the variance input.
ScheduleRun RunSchedule(const LearningRateSchedule::Params& params, int ticks, Signal desired, Signal actual,
                        Signal variance = nullptr) {
  const bool reads_variance = static_cast<bool>(variance);
  DiagramBuilder builder;
  auto& source = builder.Add<ScriptedResiduals>("script", std::move(desired), std::move(actual),
                                                reads_variance ? std::move(variance) : Constant(0.0, 0.0));
  auto& schedule = builder.Add<LearningRateSchedule>("schedule", kJoints, params, kDt, reads_variance);
  builder.Connect(source.output("qdd_desired"), schedule.input("qdd_desired"));
  builder.Connect(source.output("qdd_actual"), schedule.input("qdd_actual"));
  if (reads_variance) builder.Connect(source.output("variance"), schedule.input("predictive_variance_ratio"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  ScheduleRun run;
  run.eta.reserve(ticks + 1);
  const OutputPort eta = schedule.output("learning_rate");
  simulator.AddMonitor([&](const Context& c) { run.eta.push_back(c.output(eta)); });
  simulator.Initialize();
  simulator.Step();
  {
    idlearn::testing::ScopedAllocationCounter counter;
    for (int k = 1; k < ticks; ++k) simulator.Step();
    run.allocations_after_first_step = counter.count();
  }
  run.rejected = schedule.RejectedSamples(simulator.context());
  run.rises = schedule.Rises(simulator.context());
  EXPECT_EQ(Eigen::Vector2d(schedule.LearningRate(simulator.context())), run.eta.back());
  return run;
}

LearningRateSchedule::Params TestParams() {
  LearningRateSchedule::Params p;
  p.min = 0.1;
  p.max = 0.9;
  p.fall_time_sec = 0.2;
  p.fast_time_sec = 0.03;
  p.slow_time_sec = 0.5;
  p.rise_ratio = 3.0;
  p.variance_threshold = 0.5;
  return p;
}

/// eta after `falls` geometric steps from max, in closed form.
double Fallen(const LearningRateSchedule::Params& p, std::int64_t falls) {
  return std::max(p.min, p.max * std::exp(-static_cast<double>(falls) * kDt / p.fall_time_sec));
}

TEST(LearningRateScheduleTest, ConstantResidualDecaysGeometricallyToTheMinimum) {
  const auto p = TestParams();
  constexpr int kTicks = 200;
  // e = qdd_d[k-1] - qdd_a[k] = 2 and -0.5: constant, so the averages agree and every update from tick 1 on falls.
  const ScheduleRun run = RunSchedule(p, kTicks, Constant(2.0, 0.5), Constant(0.0, 1.0));
  // Ticks to reach the minimum: max exp(-n dt / T) <= min  <=>  n >= T ln(max / min) / dt.
  const auto falls_to_min = static_cast<std::int64_t>(std::ceil(p.fall_time_sec * std::log(p.max / p.min) / kDt));
  ASSERT_LT(falls_to_min + 2, kTicks);
  for (int k = 0; k <= kTicks; ++k) {
    const double expected = Fallen(p, std::max(0, k - 1));  // updates of ticks 1..k-1 fell
    for (int j = 0; j < kJoints; ++j) EXPECT_NEAR(run.eta[k][j], expected, 1e-12 * expected) << "tick " << k;
  }
  EXPECT_GT(run.eta[falls_to_min][0], p.min);  // one update short of the minimum
  EXPECT_EQ(run.eta[falls_to_min + 1][0], p.min);
  EXPECT_EQ(run.eta.back()[1], p.min);
  EXPECT_EQ(run.rejected, 0);
  EXPECT_EQ(run.rises, 0);
}

TEST(LearningRateScheduleTest, AStepUpOfTheResidualJumpsBackToTheMaximumWhenTheFastAverageLeads) {
  const auto p = TestParams();
  constexpr int kStep = 100;  // updates from tick kStep on see e = 3 instead of 1 (joint 0; joint 1 stays at 1)
  constexpr int kTicks = 200;
  const Signal desired = [](std::int64_t k) { return Eigen::Vector2d(k + 1 >= kStep ? 3.0 : 1.0, 1.0); };
  const ScheduleRun run = RunSchedule(p, kTicks, desired, Constant(0.0, 0.0));
  // Closed forms after n >= 1 updates at e^2 = b from averages at a: x_n = b + (a - b) (1 - gain)^n.
  const double a = 1.0, b = 9.0;
  const double keep_fast = std::exp(-kDt / p.fast_time_sec), keep_slow = std::exp(-kDt / p.slow_time_sec);
  int jump_after = 0;  // updates at the new residual until fast > ratio x slow
  for (int n = 1; n < 100 && jump_after == 0; ++n) {
    const double fast = b + (a - b) * std::pow(keep_fast, n), slow = b + (a - b) * std::pow(keep_slow, n);
    if (fast > p.rise_ratio * slow) jump_after = n;
  }
  ASSERT_GT(jump_after, 1);  // the test is not about the first update alone
  // Until the step: the geometric fall. Then fast > slow: eta held, until the update that jumps.
  const double before = Fallen(p, kStep - 1);
  EXPECT_NEAR(run.eta[kStep][0], before, 1e-12 * before);
  for (int k = kStep + 1; k < kStep + jump_after; ++k) EXPECT_EQ(run.eta[k][0], run.eta[kStep][0]) << "tick " << k;
  EXPECT_EQ(run.eta[kStep + jump_after][0], p.max);
  EXPECT_EQ(run.eta.back()[0], p.max);  // the fast average stays above the slow one while both rise to b
  EXPECT_NEAR(run.eta.back()[1], Fallen(p, kTicks - 1), 1e-12);
  EXPECT_EQ(run.rises, 1);
}

TEST(LearningRateScheduleTest, AnInitialRateStartsTheFallThereAndAJumpStillGoesToTheMaximum) {
  auto p = TestParams();
  p.initial = 0.3;                          // in [min 0.1, max 0.9]
  constexpr int kStep = 100, kTicks = 160;  // joint 0's residual steps from 1 to 3 at the update of tick kStep
  const Signal desired = [](std::int64_t k) { return Eigen::Vector2d(k + 1 >= kStep ? 3.0 : 1.0, 1.0); };
  const ScheduleRun run = RunSchedule(p, kTicks, desired, Constant(0.0, 0.0));
  EXPECT_EQ(run.eta[0], Eigen::Vector2d::Constant(0.3));
  for (int k = 1; k < kStep; ++k) {  // the closed-form fall from 0.3, floored at min
    const double expected = std::max(p.min, 0.3 * std::exp(-static_cast<double>(k - 1) * kDt / p.fall_time_sec));
    for (int j = 0; j < kJoints; ++j) EXPECT_NEAR(run.eta[k][j], expected, 1e-12 * expected) << "tick " << k;
  }
  EXPECT_EQ(run.eta.back()[0], p.max);  // the step is a sudden change: max, not the initial rate
  EXPECT_EQ(run.eta.back()[1], p.min);
  EXPECT_EQ(run.rises, 1);
  // At the minimum from the start: nothing to fall, held there until a change.
  p.initial = p.min;
  const ScheduleRun low = RunSchedule(p, 50, Constant(1.0, 1.0), Constant(0.0, 0.0));
  for (const auto& eta : low.eta) EXPECT_EQ(eta, Eigen::Vector2d::Constant(p.min));
}

TEST(LearningRateScheduleTest, ExtremeAndNonFiniteInputsKeepEtaWithinItsBoundsAndAreCounted) {
  const auto p = TestParams();
  constexpr int kTicks = 300;
  const std::vector<double> values = {1e300, 0.0, kNaN, -1e300, 0.0, kInf, 1e-300, 1e300, -kInf, 0.0, 3.0};
  const Signal desired = [&values](std::int64_t k) { return Eigen::Vector2d(values[k % values.size()], 1e300); };
  const Signal actual = [&values](std::int64_t k) { return Eigen::Vector2d(0.0, -values[(k * 7) % values.size()]); };
  const ScheduleRun run = RunSchedule(p, kTicks, desired, actual);
  std::int64_t non_finite_ticks = 0;
  for (int k = 0; k <= kTicks; ++k) {
    for (int j = 0; j < kJoints; ++j) {
      EXPECT_TRUE(std::isfinite(run.eta[k][j]));
      EXPECT_GE(run.eta[k][j], p.min);
      EXPECT_LE(run.eta[k][j], p.max);
    }
    if (k == 0 || k == kTicks) continue;
    // The update of tick k uses qdd_d[k-1] - qdd_a[k]; a joint with a non-finite one keeps its eta.
    const Eigen::Vector2d e = desired(k - 1) - actual(k);
    if (!e.allFinite()) ++non_finite_ticks;
    for (int j = 0; j < kJoints; ++j) {
      if (!std::isfinite(e[j])) {
        EXPECT_EQ(run.eta[k + 1][j], run.eta[k][j]) << "tick " << k << " joint " << j;
      }
    }
  }
  EXPECT_GT(non_finite_ticks, 20);
  EXPECT_EQ(run.rejected, non_finite_ticks);
  // Only NaN: nothing is averaged and eta stays at the maximum.
  const ScheduleRun all_nan = RunSchedule(p, 50, Constant(kNaN, kNaN), Constant(0.0, 0.0));
  for (const auto& eta : all_nan.eta) EXPECT_EQ(eta, Eigen::Vector2d::Constant(p.max));
  EXPECT_EQ(all_nan.rejected, 49);
  // Only zero residuals: f = s = 0 is "accurate", eta falls to the minimum and stays there.
  const ScheduleRun zero = RunSchedule(p, 100, Constant(0.0, 0.0), Constant(0.0, 0.0));
  EXPECT_EQ(zero.eta.back(), Eigen::Vector2d::Constant(p.min));
}

TEST(LearningRateScheduleTest, APredictiveVarianceAboveTheThresholdRaisesEtaAndStopsTheFall) {
  const auto p = TestParams();                        // threshold 0.5
  constexpr int kHigh = 40, kLow = 60, kTicks = 120;  // variance 0.9 at ticks [kHigh, kLow), else 0.1 (joint 0)
  const Signal variance = [](std::int64_t k) { return Eigen::Vector2d(k >= kHigh && k < kLow ? 0.9 : 0.1, 0.1); };
  const ScheduleRun run = RunSchedule(p, kTicks, Constant(1.0, 1.0), Constant(0.0, 0.0), variance);
  // Constant residual: falls from tick 1; the update of tick kHigh sees the variance rise and jumps.
  const double before = Fallen(p, kHigh - 1);
  EXPECT_NEAR(run.eta[kHigh][0], before, 1e-12 * before);
  for (int k = kHigh + 1; k <= kLow; ++k) EXPECT_EQ(run.eta[k][0], p.max) << "tick " << k;  // held while high
  for (int k = kLow + 1; k < kTicks; ++k) {  // the fall resumes from max at the update of tick kLow
    const double expected = Fallen(p, k - kLow);
    EXPECT_NEAR(run.eta[k][0], expected, 1e-12 * expected) << "tick " << k;
  }
  EXPECT_NEAR(run.eta.back()[1], Fallen(p, kTicks - 1), 1e-12);
  EXPECT_EQ(run.rises, 1);
  // A variance that is high from the start does not count as a rise from max, and eta never falls.
  const ScheduleRun high = RunSchedule(p, 50, Constant(1.0, 1.0), Constant(0.0, 0.0), Constant(0.9, 0.9));
  EXPECT_EQ(high.eta.back(), Eigen::Vector2d::Constant(p.max));
  EXPECT_EQ(high.rises, 0);
  // A non-finite variance is rejected like a non-finite residual: eta kept.
  const ScheduleRun all_nan = RunSchedule(p, 50, Constant(1.0, 1.0), Constant(0.0, 0.0), Constant(kNaN, 0.1));
  EXPECT_EQ(all_nan.eta.back()[0], p.max);
  EXPECT_NEAR(all_nan.eta.back()[1], Fallen(p, 49), 1e-12);
  EXPECT_EQ(all_nan.rejected, 49);
}

TEST(LearningRateScheduleTest, SameScriptGivesBitIdenticalRatesWithoutHeapAllocationPerTick) {
  const auto p = TestParams();
  std::mt19937 random(7);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<Eigen::Vector2d> table(400);
  for (std::size_t k = 0; k < table.size(); ++k) {
    const double scale = k > 200 && k < 230 ? 20.0 : 1.0;  // a burst the schedule reacts to
    table[k] = Eigen::Vector2d(scale * normal(random), normal(random));
  }
  const Signal desired = [&table](std::int64_t k) { return table[k]; };
  const ScheduleRun first = RunSchedule(p, 399, desired, Constant(0.0, 0.0), Constant(0.2, 0.3));
  const ScheduleRun second = RunSchedule(p, 399, desired, Constant(0.0, 0.0), Constant(0.2, 0.3));
  ASSERT_EQ(first.eta.size(), second.eta.size());
  for (std::size_t k = 0; k < first.eta.size(); ++k) EXPECT_EQ(first.eta[k], second.eta[k]) << "tick " << k;
  EXPECT_GT(first.rises, 0);
  EXPECT_LT(first.eta[200][0], p.max);  // it had fallen before the burst
  EXPECT_EQ(first.allocations_after_first_step, 0);
}

TEST(LearningRateScheduleTest, ParametersOutOfRangeAreRefusedNamingThem) {
  const auto refused = [](const std::function<void(LearningRateSchedule::Params&)>& change,
                          std::initializer_list<testing::MessagePart> parts) {
    LearningRateSchedule::Params p = TestParams();
    change(p);
    return testing::ThrowsWithMessage<std::invalid_argument>([&] { LearningRateSchedule(kJoints, p, kDt); }, parts);
  };
  using P = LearningRateSchedule::Params;
  EXPECT_TRUE(refused([](P& p) { p.min = 0.0; }, {"min", "> 0"}));
  EXPECT_TRUE(refused([](P& p) { p.max = 0.05; }, {"max", ">= min"}));
  EXPECT_TRUE(refused([](P& p) { p.max = kInf; }, {"max", "finite"}));
  EXPECT_TRUE(refused([](P& p) { p.fall_time_sec = kNaN; }, {"fall_time_sec", "> 0"}));
  EXPECT_TRUE(refused([](P& p) { p.fast_time_sec = -1.0; }, {"fast_time_sec", "> 0"}));
  EXPECT_TRUE(refused([](P& p) { p.slow_time_sec = 0.03; }, {"slow_time_sec", "> fast_time_sec"}));
  EXPECT_TRUE(refused([](P& p) { p.rise_ratio = 0.5; }, {"rise_ratio", ">= 1"}));
  EXPECT_TRUE(refused([](P& p) { p.variance_threshold = 1.5; }, {"variance_threshold", "(0, 1]"}));
  EXPECT_TRUE(refused([](P& p) { p.initial = 0.05; }, {"initial", "[min, max]", "0.05"}));
  EXPECT_TRUE(refused([](P& p) { p.initial = 1.0; }, {"initial", "[min, max]"}));
  EXPECT_TRUE(refused([](P& p) { p.initial = kNaN; }, {"initial", "[min, max]"}));
  EXPECT_TRUE(refused([](P& p) { p.initial = -0.5; }, {"initial", "0 (= max)"}));
  EXPECT_TRUE(testing::ThrowsWithMessage<std::invalid_argument>([] { LearningRateSchedule(0, TestParams(), kDt); },
                                                                {"num_joints", ">= 1"}));
  EXPECT_TRUE(testing::ThrowsWithMessage<std::invalid_argument>(
      [] { LearningRateSchedule(kJoints, TestParams(), 0.0); }, {"period_sec", "> 0"}));
}

}  // namespace
}  // namespace idlearn
