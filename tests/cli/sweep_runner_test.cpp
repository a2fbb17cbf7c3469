#include "diagrams/cli/sweep_runner.h"

#include <gtest/gtest.h>

#include <atomic>
#include <cstdint>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "diagrams/planar/planar_config.h"
#include "diagrams/planar/planar_scenario.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

/// Short runs with distinct settings (1 s simulated keeps the sweep fast).
std::vector<PlanarConfig> DistinctConfigs() {
  std::vector<PlanarConfig> configs;
  const ControllerVariant variants[] = {ControllerVariant::kGpConst, ControllerVariant::kConst,
                                        ControllerVariant::kNone, ControllerVariant::kConst,
                                        ControllerVariant::kGpConst};
  for (int i = 0; i < 5; ++i) {
    PlanarConfig c;
    c.duration_sec = 1.0;
    c.variant = variants[i];
    c.learning_rate = 0.1 + 0.2 * i;
    c.noise_std = i % 2 == 0 ? 1e-4 : 1e-3;
    c.seed = 11 + 3 * i;
    configs.push_back(c);
  }
  return configs;
}

/// The planar sweep, as `idlearn run` runs it.
std::vector<PlanarRunResult> RunPlanar(const std::vector<PlanarConfig>& configs, int threads,
                                       const std::function<void(int, int)>& progress = {}) {
  return RunSweep<PlanarRunResult>(
      configs, threads, [](const PlanarConfig& c) { return PlanarScenario(c).Run(); }, progress);
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

/// Every simulated metric equal bit for bit (wall-clock fields excluded).
::testing::AssertionResult SameMetrics(const PlanarRunResult& a, const PlanarRunResult& b) {
  const std::pair<const char*, std::pair<double, double>> reals[] = {
      {"tracking_error_position", {a.tracking_error_position, b.tracking_error_position}},
      {"tracking_error_acceleration", {a.tracking_error_acceleration, b.tracking_error_acceleration}},
      {"mean_abs_offset", {a.mean_abs_offset, b.mean_abs_offset}},
      {"mean_abs_gp_feedforward", {a.mean_abs_gp_feedforward, b.mean_abs_gp_feedforward}},
      {"max_abs_position_error", {a.max_abs_position_error, b.max_abs_position_error}}};
  for (const auto& [name, values] : reals) {
    if (!SameBits(values.first, values.second)) {
      return ::testing::AssertionFailure() << name << ": " << values.first << " vs " << values.second;
    }
  }
  const std::pair<const char*, std::pair<std::int64_t, std::int64_t>> counts[] = {
      {"rejected_samples", {a.rejected_samples, b.rejected_samples}},
      {"jitter_recoveries", {a.jitter_recoveries, b.jitter_recoveries}},
      {"accepted_hyperparameter_updates", {a.accepted_hyperparameter_updates, b.accepted_hyperparameter_updates}},
      {"rejected_hyperparameter_updates", {a.rejected_hyperparameter_updates, b.rejected_hyperparameter_updates}},
      {"ticks", {a.ticks, b.ticks}},
      {"integrator_steps", {a.integrator_steps, b.integrator_steps}}};
  for (const auto& [name, values] : counts) {
    if (values.first != values.second) {
      return ::testing::AssertionFailure() << name << ": " << values.first << " vs " << values.second;
    }
  }
  return ::testing::AssertionSuccess();
}

TEST(SweepRunnerTest, ResultsComeBackInTheOrderOfTheConfigs) {
  const auto configs = DistinctConfigs();
  const auto results = RunPlanar(configs, 2);
  ASSERT_EQ(results.size(), configs.size());
  for (std::size_t i = 0; i < configs.size(); ++i) {
    SCOPED_TRACE("run " + std::to_string(i));
    EXPECT_EQ(results[i].config.variant, configs[i].variant);
    EXPECT_EQ(results[i].config.learning_rate, configs[i].learning_rate);
    EXPECT_EQ(results[i].config.noise_std, configs[i].noise_std);
    EXPECT_EQ(results[i].config.seed, configs[i].seed);
    EXPECT_EQ(results[i].ticks, 100);  // 1 s at 100 Hz
    // The result is that of running the configuration directly.
    EXPECT_TRUE(SameMetrics(results[i], PlanarScenario(configs[i]).Run()));
  }
}

TEST(SweepRunnerTest, TwoThreadsGiveTheSameMetricsAsOne) {
  const auto configs = DistinctConfigs();
  const auto serial = RunPlanar(configs, 1);
  const auto parallel = RunPlanar(configs, 2);
  const auto oversubscribed = RunPlanar(configs, 16);  // more threads than runs
  ASSERT_EQ(serial.size(), configs.size());
  ASSERT_EQ(parallel.size(), configs.size());
  ASSERT_EQ(oversubscribed.size(), configs.size());
  for (std::size_t i = 0; i < configs.size(); ++i) {
    EXPECT_TRUE(SameMetrics(serial[i], parallel[i])) << "run " << i;
    EXPECT_TRUE(SameMetrics(serial[i], oversubscribed[i])) << "run " << i;
  }
  // The runs differ from each other, so equal metrics are not trivially equal.
  EXPECT_FALSE(SameMetrics(serial[0], serial[4]));
}

TEST(SweepRunnerTest, ProgressIsReportedOncePerRunUpToTheTotal) {
  const auto configs = DistinctConfigs();
  for (int threads : {1, 2}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    std::vector<std::pair<int, int>> calls;  // guarded by RunSweep's lock
    RunPlanar(configs, threads, [&calls](int done, int total) { calls.emplace_back(done, total); });
    ASSERT_EQ(calls.size(), configs.size());
    for (std::size_t i = 0; i < calls.size(); ++i) {
      EXPECT_EQ(calls[i].first, static_cast<int>(i) + 1);
      EXPECT_EQ(calls[i].second, static_cast<int>(configs.size()));
    }
  }
}

TEST(SweepRunnerTest, EmptySweepRunsNothing) {
  int calls = 0;
  EXPECT_TRUE(RunPlanar({}, 2, [&calls](int, int) { ++calls; }).empty());
  EXPECT_TRUE(RunPlanar({}, 0).empty());
  int jobs = 0;
  RunParallel(
      0, 2, [&jobs](std::size_t) { ++jobs; }, [&calls](int, int) { ++calls; });
  EXPECT_EQ(jobs, 0);
  EXPECT_EQ(calls, 0);
}

TEST(SweepRunnerTest, AnExceptionOfOneRunIsRethrown) {
  for (int threads : {1, 2}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    std::atomic<int> ran{0};
    int calls = 0;
    EXPECT_THROWS_MESSAGE(RunParallel(
                              8, threads,
                              [&ran](std::size_t i) {
                                ++ran;
                                if (i == 2) throw std::invalid_argument("run 2 failed: nope");
                              },
                              [&calls](int, int) { ++calls; }),
                          std::invalid_argument, "run 2 failed", "nope");
    EXPECT_LT(calls, 8);  // the failed run is not counted as done
    EXPECT_LE(calls, ran.load());
  }
  // An invalid parameter in a run's diagram is rethrown as well, naming the block.
  auto configs = DistinctConfigs();
  configs[4].gp.window_size = 1;
  EXPECT_THROWS_MESSAGE(RunPlanar(configs, 2), std::invalid_argument, "block 'gp'");
}

}  // namespace
}  // namespace idlearn
