#include "blocks/sensor_fault_injector.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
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
using Fault = SensorFaultInjector::ScheduledFault;
using Kind = SensorFaultInjector::FaultKind;

/// Outputs "q" = (k, 10 k) at tick k: every clean value is known in closed form.
class TickRamp final : public Block {
 public:
  TickRamp() {
    DeclareOutputPort(
        "q", 2,
        [](const BlockContext& c, VectorView out) {
          out[0] = static_cast<double>(c.tick());
          out[1] = 10.0 * static_cast<double>(c.tick());
        },
        DependsOn::Nothing());
  }
};

Eigen::Vector2d Clean(int k) { return Eigen::Vector2d(k, 10.0 * k); }

/// The corrupted signal at ticks 0..ticks-1 with Context seed `seed`.
std::vector<Eigen::VectorXd> RunInjector(const SensorFaultInjector::Params& params, int ticks, std::uint64_t seed = 7) {
  DiagramBuilder builder;
  auto& ramp = builder.Add<TickRamp>("sensor");
  auto& faults = builder.Add<SensorFaultInjector>("faults", 2, params, kDt);
  builder.Connect(ramp.output("q"), faults.input("signal"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  simulator.context().SetRandomSeed(seed);
  std::vector<Eigen::VectorXd> out;
  simulator.AddMonitor([&](const Context& c) { out.push_back(c.output(faults.output("corrupted"))); });
  simulator.Initialize();
  for (int k = 1; k < ticks; ++k) simulator.Step();
  return out;
}

TEST(SensorFaultInjectorTest, WithoutFaultsTheSignalPassesUnchanged) {
  const auto out = RunInjector({}, 50);
  for (int k = 0; k < 50; ++k) EXPECT_EQ(out[k], Eigen::VectorXd(Clean(k))) << "tick " << k;
  EXPECT_FALSE(SensorFaultInjector::Params{}.InjectsFaults());
}

TEST(SensorFaultInjectorTest, ScheduledFaultsCorruptExactlyTheirTicksAndJoints) {
  SensorFaultInjector::Params params;
  params.scheduled = {Fault{Kind::kNaN, 3, 2, -1, 0.0}, Fault{Kind::kInfinity, 8, 1, 1, 0.0},
                      Fault{Kind::kSpike, 10, 1, 0, 1.0}, Fault{Kind::kHold, 15, 4, -1, 0.0},
                      Fault{Kind::kSpike, 17, 1, -1, -0.5}};
  const auto out = RunInjector(params, 30);
  for (int k = 0; k < 30; ++k) {
    Eigen::Vector2d expected = Clean(k);
    if (k == 3 || k == 4) expected.setConstant(std::numeric_limits<double>::quiet_NaN());
    if (k == 8) expected[1] = std::numeric_limits<double>::infinity();
    if (k == 10) expected[0] += 1.0;
    if (k >= 15 && k < 19) expected = Clean(14);  // held at the last value before the fault
    if (k == 17) expected += Eigen::Vector2d(-0.5, -0.5);
    for (int i = 0; i < 2; ++i) {
      if (std::isnan(expected[i])) {
        EXPECT_TRUE(std::isnan(out[k][i])) << "tick " << k << " entry " << i;
      } else {
        EXPECT_EQ(out[k][i], expected[i]) << "tick " << k << " entry " << i;
      }
    }
  }
}

TEST(SensorFaultInjectorTest, RandomFaultsHaveTheirRatesAndAreReproducible) {
  constexpr int kTicks = 20000;
  SensorFaultInjector::Params params;
  params.nan_probability = 0.01;
  params.spike_probability = 0.02;
  params.spike_size = 1.0;
  const auto out = RunInjector(params, kTicks);
  int nans = 0, spikes = 0;
  for (int k = 0; k < kTicks; ++k) {
    if (std::isnan(out[k][0])) {
      ++nans;
      EXPECT_TRUE(std::isnan(out[k][1]));  // the whole sample
    } else if (out[k][0] != Clean(k)[0]) {
      ++spikes;
      EXPECT_EQ(out[k][0], Clean(k)[0] + 1.0);
      EXPECT_EQ(out[k][1], Clean(k)[1] + 1.0);
    }
  }
  // Binomial counts: mean n p, std sqrt(n p (1 - p)) = 14 and 20; 5 std either side.
  EXPECT_NEAR(nans, 0.01 * kTicks, 5 * 14.1);
  EXPECT_NEAR(spikes, 0.02 * 0.99 * kTicks, 5 * 19.7);
  // The same seed gives the same faults; another seed other ones.
  const auto again = RunInjector(params, kTicks);
  const auto other = RunInjector(params, kTicks, 8);
  int differ = 0;
  for (int k = 0; k < kTicks; ++k) {
    EXPECT_TRUE(out[k].cwiseEqual(again[k]).all() || (std::isnan(out[k][0]) && std::isnan(again[k][0])));
    if (std::isnan(out[k][0]) != std::isnan(other[k][0])) ++differ;
  }
  EXPECT_GT(differ, 0);
}

TEST(SensorFaultInjectorTest, RandomDropoutsLastTheirLengthAndReadNaNOrHold) {
  for (const bool holds : {false, true}) {
    SensorFaultInjector::Params params;
    params.dropout_probability = 0.01;
    params.dropout_ticks = 5;
    params.dropout_holds = holds;
    const int ticks = 20000;
    const auto out = RunInjector(params, ticks);
    int faulty = 0, runs = 0;
    for (int k = 0; k < ticks; ++k) {
      const bool bad = holds ? out[k][0] != Clean(k)[0] : std::isnan(out[k][0]);
      if (!bad) continue;
      ++faulty;
      const bool starts = k == 0 || (holds ? out[k - 1][0] == Clean(k - 1)[0] : !std::isnan(out[k - 1][0]));
      if (starts && k < ticks - 10) ++runs;  // a run at the very end may be cut short
      if (holds) {
        // Held at the last clean value before the run.
        int start = k;
        while (start > 0 && out[start - 1][0] != Clean(start - 1)[0]) --start;
        EXPECT_EQ(out[k][0], start > 0 ? Clean(start - 1)[0] : 0.0) << "tick " << k;
        EXPECT_EQ(out[k][1], start > 0 ? Clean(start - 1)[1] : 0.0) << "tick " << k;
      }
    }
    ASSERT_GT(runs, 100);
    // Every run is at least 5 ticks long (overlapping dropouts merge into longer runs).
    EXPECT_GE(faulty, 5 * runs) << (holds ? "held" : "NaN");
    // About 1 - (1 - p)^5 = 4.9% of the ticks are in a dropout.
    EXPECT_NEAR(static_cast<double>(faulty) / ticks, 1.0 - std::pow(0.99, 5), 0.015);
  }
}

TEST(SensorFaultInjectorTest, TicksAllocateNothing) {
  SensorFaultInjector::Params params;
  params.nan_probability = 0.05;
  params.spike_probability = 0.05;
  params.dropout_probability = 0.02;
  params.dropout_holds = true;
  params.scheduled = {Fault{Kind::kHold, 10, 30, 0, 0.0}};
  DiagramBuilder builder;
  auto& ramp = builder.Add<TickRamp>("sensor");
  auto& faults = builder.Add<SensorFaultInjector>("faults", 2, params, kDt);
  builder.Connect(ramp.output("q"), faults.input("signal"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  simulator.Initialize();
  idlearn::testing::ScopedAllocationCounter counter;
  for (int k = 0; k < 200; ++k) simulator.Step();
  EXPECT_EQ(counter.count(), 0);
}

TEST(SensorFaultInjectorTest, InvalidParametersAreNamedWithTheirRange) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  auto with = [](auto change) {
    SensorFaultInjector::Params params;
    change(params);
    return params;
  };
  EXPECT_THROWS_MESSAGE(SensorFaultInjector(0, {}, kDt), std::invalid_argument, "size", ">= 1");
  EXPECT_THROWS_MESSAGE(SensorFaultInjector(2, {}, 0.0), std::invalid_argument, "period_sec", "> 0");
  EXPECT_THROWS_MESSAGE(SensorFaultInjector(2, with([](auto& p) { p.nan_probability = 1.5; }), kDt),
                        std::invalid_argument, "nan_probability", "[0, 1]", "1.5");
  EXPECT_THROWS_MESSAGE(SensorFaultInjector(2, with([&](auto& p) { p.spike_probability = nan; }), kDt),
                        std::invalid_argument, "spike_probability", "[0, 1]");
  EXPECT_THROWS_MESSAGE(SensorFaultInjector(2, with([](auto& p) { p.dropout_probability = -0.1; }), kDt),
                        std::invalid_argument, "dropout_probability", "[0, 1]");
  EXPECT_THROWS_MESSAGE(SensorFaultInjector(2, with([&](auto& p) { p.spike_size = nan; }), kDt), std::invalid_argument,
                        "spike_size", "finite");
  EXPECT_THROWS_MESSAGE(SensorFaultInjector(2, with([](auto& p) { p.dropout_ticks = 0; }), kDt), std::invalid_argument,
                        "dropout_ticks", "[1, 100000]");
  EXPECT_THROWS_MESSAGE(SensorFaultInjector(2, with([](auto& p) {
                                              p.scheduled = {Fault{}, Fault{Kind::kNaN, -1, 1, -1, 0.0}};
                                            }),
                                            kDt),
                        std::invalid_argument, "scheduled fault 1", "first_tick", ">= 0");
  EXPECT_THROWS_MESSAGE(SensorFaultInjector(2, with([](auto& p) {
                                              p.scheduled = {Fault{Kind::kNaN, 0, 0, -1, 0.0}};
                                            }),
                                            kDt),
                        std::invalid_argument, "scheduled fault 0", "num_ticks", ">= 1");
  EXPECT_THROWS_MESSAGE(SensorFaultInjector(2, with([](auto& p) {
                                              p.scheduled = {Fault{Kind::kNaN, 0, 1, 2, 0.0}};
                                            }),
                                            kDt),
                        std::invalid_argument, "scheduled fault 0", "joint", "-1 (all) or in [0, 1]");
  EXPECT_THROWS_MESSAGE(SensorFaultInjector(2, with([&](auto& p) {
                                              p.scheduled = {Fault{Kind::kSpike, 0, 1, 0, nan}};
                                            }),
                                            kDt),
                        std::invalid_argument, "scheduled fault 0", "spike", "finite");
}

}  // namespace
}  // namespace idlearn
