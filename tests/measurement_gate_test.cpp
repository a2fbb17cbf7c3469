#include "blocks/measurement_gate.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "blocks/finite_difference_estimator.h"
#include "blocks/framework/block.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "blocks/offset_adapter.h"
#include "diagrams/config_error.h"
#include "diagrams/config_schema.h"
#include "diagrams/measurement_gate_config_keys.h"
#include "tests/allocation_counter.h"
#include "tests/error_message_assertions.h"

namespace idlearn {
namespace {

constexpr double kDt = 0.01;
const double kNaN = std::numeric_limits<double>::quiet_NaN();
const double kInf = std::numeric_limits<double>::infinity();

/// Outputs "q" = row `tick` of a table (reading no input).
class ScriptedPositions final : public Block {
 public:
  explicit ScriptedPositions(std::vector<Eigen::VectorXd> rows) : rows_(std::move(rows)) {
    DeclareOutputPort(
        "q", static_cast<int>(rows_.front().size()),
        [this](const BlockContext& c, VectorView out) { out = rows_.at(static_cast<std::size_t>(c.tick())); },
        DependsOn::Nothing());
  }

 private:
  std::vector<Eigen::VectorXd> rows_;
};

MeasurementGate::Params GateParams(double max_acceleration = 10.0, double noise_allowance = 0.0,
                                   int max_consecutive_replacements = 5) {
  MeasurementGate::Params params;
  params.enabled = true;
  params.max_acceleration = max_acceleration;
  params.noise_allowance = noise_allowance;
  params.max_consecutive_replacements = max_consecutive_replacements;
  return params;
}

struct GateRun {
  std::vector<Eigen::VectorXd> q;  // gated output per tick
  std::vector<double> fault;       // "fault" per tick
  std::vector<double> trusted;     // "sample_trusted" per tick
  std::int64_t rejected = 0;
  std::int64_t relocks = 0;
};

/// Runs the gate over every row of `samples` (one tick each). With `initial` = (q0, qdot0, qdd0), calls
/// SetInitialMotion first.
GateRun RunGate(const std::vector<Eigen::VectorXd>& samples, const MeasurementGate::Params& params,
                const std::vector<Eigen::VectorXd>* initial = nullptr) {
  std::vector<Eigen::VectorXd> rows = samples;
  rows.push_back(samples.back());  // the simulator evaluates the outputs once more after the last step
  DiagramBuilder builder;
  auto& source = builder.Add<ScriptedPositions>("sensor", rows);
  auto& gate = builder.Add<MeasurementGate>("gate", static_cast<int>(samples.front().size()), params, kDt);
  builder.Connect(source.output("q"), gate.input("q"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  if (initial != nullptr) gate.SetInitialMotion(simulator.context(), (*initial)[0], (*initial)[1], (*initial)[2]);
  GateRun run;
  simulator.AddMonitor([&](const Context& c) {
    run.q.push_back(c.output(gate.output("q")));
    run.fault.push_back(c.output(gate.output("fault"))[0]);
    run.trusted.push_back(c.output(gate.output("sample_trusted"))[0]);
  });
  simulator.Initialize();
  for (std::size_t k = 0; k < samples.size(); ++k) simulator.Step();
  run.q.resize(samples.size());
  run.fault.resize(samples.size());
  run.trusted.resize(samples.size());
  run.rejected = gate.RejectedSamples(simulator.context());
  run.relocks = gate.Relocks(simulator.context());
  return run;
}

/// q_i(t) = c0_i + c1_i t + c2_i t^2 at t = k dt, for k in [0, ticks).
std::vector<Eigen::VectorXd> Quadratic(const Eigen::VectorXd& c0, const Eigen::VectorXd& c1, const Eigen::VectorXd& c2,
                                       int ticks) {
  std::vector<Eigen::VectorXd> q;
  for (int k = 0; k < ticks; ++k) {
    const double t = k * kDt;
    q.push_back(c0 + c1 * t + c2 * t * t);
  }
  return q;
}

/// Two joints: q0 = 0.3 - 1.2 t + 2.5 t^2, q1 = -0.7 + 0.4 t - 0.8 t^2 (|qdd| <= 5 < a_max = 10).
std::vector<Eigen::VectorXd> TwoJointQuadratic(int ticks) {
  return Quadratic(Eigen::Vector2d(0.3, -0.7), Eigen::Vector2d(-1.2, 0.4), Eigen::Vector2d(2.5, -0.8), ticks);
}

void ExpectPassedThrough(const GateRun& run, const std::vector<Eigen::VectorXd>& samples, int k) {
  ASSERT_EQ(run.q[k].size(), samples[k].size());
  for (Eigen::Index i = 0; i < samples[k].size(); ++i) EXPECT_EQ(run.q[k][i], samples[k][i]) << "tick " << k;
  EXPECT_EQ(run.fault[k], 0.0) << "tick " << k;
}

TEST(MeasurementGateTest, CleanMotionUnderTheLimitsPassesBitForBit) {
  const auto samples = TwoJointQuadratic(200);
  for (const bool with_initial_motion : {false, true}) {
    const std::vector<Eigen::VectorXd> initial = {samples[0], Eigen::Vector2d(-1.2, 0.4), Eigen::Vector2d(5.0, -1.6)};
    const GateRun run = RunGate(samples, GateParams(), with_initial_motion ? &initial : nullptr);
    for (int k = 0; k < 200; ++k) ExpectPassedThrough(run, samples, k);
    EXPECT_EQ(run.rejected, 0);
    EXPECT_EQ(run.relocks, 0);
  }
}

TEST(MeasurementGateTest, BoundedAccelerationWithBoundedNoiseIsNeverRejected) {
  // The rule's guarantee: |qdd| <= a_max and |noise| <= delta never trip it. Bang-bang accelerations at
  // 0.999 a_max and noise alternating at +-0.999 delta come as close to the bound as rounding allows.
  constexpr double kMaxAcceleration = 20.0, kNoise = 1e-4;
  std::vector<Eigen::VectorXd> samples;
  double q = 0.1, v = -0.3;
  for (int k = 0; k < 400; ++k) {
    const double noise = ((k / 3) % 2 == 0 ? 1.0 : -1.0) * 0.999 * kNoise;
    samples.push_back(Eigen::VectorXd::Constant(1, q + noise));
    const double a = ((k / 7) % 2 == 0 ? 1.0 : -1.0) * 0.999 * kMaxAcceleration;
    q += v * kDt + 0.5 * a * kDt * kDt;
    v += a * kDt;
  }
  const GateRun run = RunGate(samples, GateParams(kMaxAcceleration, kNoise));
  for (int k = 0; k < 400; ++k) ExpectPassedThrough(run, samples, k);
  EXPECT_EQ(run.rejected, 0);
}

TEST(MeasurementGateTest, TheThresholdIsTheDocumentedClosedForm) {
  const MeasurementGate gate(1, GateParams(10.0, 2e-3), kDt);
  for (int j = 1; j <= 4; ++j) {
    for (int d = 1; d <= 3; ++d) {
      EXPECT_DOUBLE_EQ(gate.Threshold(j, d), 0.5 * 10.0 * kDt * kDt * j * (j + d) + 2.0 * (1.0 + double(j) / d) * 2e-3)
          << "j " << j << " d " << d;
    }
  }
  // A step just inside the threshold passes, just outside it is replaced (q = 1, then 1 + step from tick 5).
  const double threshold = gate.Threshold(1, 1);
  for (const double step : {0.999 * threshold, -0.999 * threshold, 1.001 * threshold, -1.001 * threshold}) {
    std::vector<Eigen::VectorXd> samples(10, Eigen::VectorXd::Constant(1, 1.0));
    for (int k = 5; k < 10; ++k) samples[k][0] += step;
    const GateRun run = RunGate(samples, GateParams(10.0, 2e-3));
    const bool rejected = std::abs(step) > threshold;
    EXPECT_EQ(run.fault[5], rejected ? 1.0 : 0.0) << "step " << step;
    EXPECT_EQ(run.q[5][0], rejected ? 1.0 : 1.0 + step) << "step " << step;
    if (!rejected) {
      EXPECT_EQ(run.rejected, 0) << "step " << step;
    }
  }
}

TEST(MeasurementGateTest, AfterABurstTheLineThroughTheGoodSamplesAroundItIsTheReference) {
  // Constant acceleration a = 8 < a_max = 10, NaN at ticks 10..12. Tick 13 is tested at j = 4 against
  // the line through ticks 8 and 9; tick 14 at j = 1 against the line through ticks 9 and 13 (d = 4),
  // whose error 0.5 a dt^2 (1 + 4) stays inside 0.5 a_max dt^2 (1 + 4): the motion is never rejected.
  auto samples = Quadratic(Eigen::VectorXd::Constant(1, 0.2), Eigen::VectorXd::Constant(1, -0.5),
                           Eigen::VectorXd::Constant(1, 4.0), 40);
  for (int k = 10; k < 13; ++k) samples[k][0] = kNaN;
  const GateRun run = RunGate(samples, GateParams(10.0, 0.0));
  for (int k = 13; k < 40; ++k) ExpectPassedThrough(run, samples, k);
  EXPECT_EQ(run.rejected, 3);
  // The same burst in a motion at a = 9.9, with a spike of 6 a_max dt^2 at tick 14: still caught.
  auto spiked = Quadratic(Eigen::VectorXd::Constant(1, 0.2), Eigen::VectorXd::Constant(1, -0.5),
                          Eigen::VectorXd::Constant(1, 4.95), 40);
  for (int k = 10; k < 13; ++k) spiked[k][0] = kNaN;
  spiked[14][0] += 6.0 * 10.0 * kDt * kDt;
  const GateRun caught = RunGate(spiked, GateParams(10.0, 0.0));
  EXPECT_EQ(caught.fault[13], 0.0);
  EXPECT_EQ(caught.fault[14], 1.0);
  EXPECT_EQ(caught.rejected, 4);
}

TEST(MeasurementGateTest, ANaNSampleIsReplacedByTheLinearExtrapolationAndCountedOnce) {
  auto samples =
      Quadratic(Eigen::Vector3d(0.1, 0.2, 0.3), Eigen::Vector3d(1.0, -2.0, 0.5), Eigen::Vector3d(2.0, 1.0, -3.0), 30);
  const auto clean = samples;
  samples[10] = Eigen::Vector3d(kNaN, kNaN, kNaN);
  const GateRun run = RunGate(samples, GateParams());
  const Eigen::Vector3d expected = 2.0 * clean[9] - clean[8];
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(run.q[10][i], expected[i], 1e-15);
  EXPECT_EQ(run.fault[10], 1.0);
  EXPECT_EQ(run.rejected, 1);  // one tick, three joints: counted once
  for (int k = 0; k < 30; ++k) {
    if (k != 10) ExpectPassedThrough(run, samples, k);
  }
}

TEST(MeasurementGateTest, ANaNBurstExtrapolatesAlongTheLineOfTheLastGoodSamples) {
  auto samples = TwoJointQuadratic(40);
  const auto clean = samples;
  for (int k = 12; k < 16; ++k) samples[k] = Eigen::Vector2d(kNaN, 0.0);  // one joint NaN: whole sample replaced
  const GateRun run = RunGate(samples, GateParams());
  for (int j = 1; j <= 4; ++j) {
    const Eigen::Vector2d expected = clean[11] + j * (clean[11] - clean[10]);
    for (int i = 0; i < 2; ++i) EXPECT_NEAR(run.q[11 + j][i], expected[i], 1e-14) << "j " << j;
    EXPECT_EQ(run.fault[11 + j], 1.0);
  }
  EXPECT_EQ(run.rejected, 4);
  EXPECT_EQ(run.relocks, 0);
  // The motion's deviation from the line after 4 replacements is within the grown threshold: accepted.
  for (int k = 16; k < 40; ++k) ExpectPassedThrough(run, samples, k);
}

TEST(MeasurementGateTest, ASpikeOrAnInfinityIsReplacedAndCountedOnce) {
  for (const double fault : {1.0, -1.0, kInf, -kInf}) {
    auto samples = TwoJointQuadratic(30);
    const auto clean = samples;
    samples[20][1] += fault;  // one joint: the whole sample is replaced
    const GateRun run = RunGate(samples, GateParams());
    const Eigen::Vector2d expected = 2.0 * clean[19] - clean[18];
    EXPECT_NEAR(run.q[20][0], expected[0], 1e-15) << fault;
    EXPECT_NEAR(run.q[20][1], expected[1], 1e-15) << fault;
    EXPECT_EQ(run.fault[20], 1.0);
    EXPECT_EQ(run.rejected, 1) << fault;
    for (int k = 21; k < 30; ++k) ExpectPassedThrough(run, samples, k);
  }
}

TEST(MeasurementGateTest, ADropoutLongerThanTheLimitHoldsThenRelocksOnTheNextFiniteSample) {
  constexpr int kLimit = 3;
  auto samples = TwoJointQuadratic(40);
  const auto clean = samples;
  for (int k = 10; k < 17; ++k) samples[k] = Eigen::Vector2d(kNaN, kNaN);  // 7 NaN ticks
  const GateRun run = RunGate(samples, GateParams(10.0, 0.0, kLimit));
  // Ticks 10..12: the line through ticks 8 and 9, extended j = 1..3 ticks.
  for (int j = 1; j <= kLimit; ++j) {
    const Eigen::Vector2d expected = clean[9] + j * (clean[9] - clean[8]);
    EXPECT_NEAR(run.q[9 + j][0], expected[0], 1e-14) << "j " << j;
    EXPECT_NEAR(run.q[9 + j][1], expected[1], 1e-14) << "j " << j;
    EXPECT_EQ(run.fault[9 + j], 1.0);
  }
  // Ticks 13..16: lock lost, the last extrapolation is held.
  for (int k = 10 + kLimit; k < 17; ++k) {
    EXPECT_EQ(run.q[k][0], run.q[9 + kLimit][0]) << "held at tick " << k;
    EXPECT_EQ(run.q[k][1], run.q[9 + kLimit][1]) << "held at tick " << k;
    EXPECT_EQ(run.fault[k], 1.0);
  }
  // Tick 17: the first finite sample relocks (accepted untested), tick 18 too, then tested as before.
  for (int k = 17; k < 40; ++k) ExpectPassedThrough(run, samples, k);
  EXPECT_EQ(run.rejected, 7);
  EXPECT_EQ(run.relocks, 1);
}

TEST(MeasurementGateTest, ARelockAcceptsAFarSampleAndTheLineThroughTheNextTwoIsTheNewReference) {
  constexpr int kLimit = 2;
  std::vector<Eigen::VectorXd> samples(20, Eigen::VectorXd::Constant(1, 1.0));
  for (int k = 5; k < 8; ++k) samples[k][0] = kNaN;  // 3 NaN ticks: 2 extrapolated, 1 held
  samples[8][0] = 1.5;                               // relock, however far
  samples[9][0] = 1.6;                               // accepted untested
  // Tick 10 is tested against 2 * 1.6 - 1.5 = 1.7: the sensor is back at 1.0, an outlier.
  const GateRun run = RunGate(samples, GateParams(10.0, 0.0, kLimit));
  EXPECT_EQ(run.q[8][0], 1.5);
  EXPECT_EQ(run.q[9][0], 1.6);
  EXPECT_NEAR(run.q[10][0], 1.7, 1e-14);
  EXPECT_NEAR(run.q[11][0], 1.8, 1e-14);
  // After kLimit replacements the gate relocks onto 1.0 at tick 12, and stays there.
  for (int k = 12; k < 20; ++k) ExpectPassedThrough(run, samples, k);
  EXPECT_EQ(run.rejected, 3 + kLimit);
  EXPECT_EQ(run.relocks, 2);
}

TEST(MeasurementGateTest, APersistentStepIsReplacedAtMostTheLimitThenAccepted) {
  constexpr int kLimit = 4;
  auto samples = TwoJointQuadratic(40);
  for (int k = 20; k < 40; ++k) samples[k] += Eigen::Vector2d(0.3, 0.0);  // e.g. a re-zeroed encoder
  const GateRun run = RunGate(samples, GateParams(10.0, 0.0, kLimit));
  for (int k = 20; k < 20 + kLimit; ++k) EXPECT_EQ(run.fault[k], 1.0) << "tick " << k;
  for (int k = 20 + kLimit; k < 40; ++k) ExpectPassedThrough(run, samples, k);  // relocked, then tested
  EXPECT_EQ(run.rejected, kLimit);
  EXPECT_EQ(run.relocks, 1);
}

TEST(MeasurementGateTest, WarmUpAcceptsTheFirstTwoFiniteSamplesAndReplacesEarlierNaNsByTheInitialState) {
  // The sensor moves at 1 m/s (0.01 m per tick) from 5.0 at tick 1.
  std::vector<Eigen::VectorXd> samples = {Eigen::VectorXd::Constant(1, kNaN), Eigen::VectorXd::Constant(1, 5.0),
                                          Eigen::VectorXd::Constant(1, kNaN), Eigen::VectorXd::Constant(1, 5.02),
                                          Eigen::VectorXd::Constant(1, 5.03), Eigen::VectorXd::Constant(1, 9.0),
                                          Eigen::VectorXd::Constant(1, 5.05)};
  const GateRun run = RunGate(samples, GateParams());
  EXPECT_EQ(run.q[0][0], 0.0);            // nothing to predict from: the initial state
  EXPECT_EQ(run.q[1][0], 5.0);            // first finite sample: accepted untested
  EXPECT_EQ(run.q[2][0], 5.0);            // one accepted sample: held
  EXPECT_EQ(run.q[3][0], 5.02);           // second finite sample: accepted untested
  EXPECT_EQ(run.q[4][0], 5.03);           // tested against 5.02 + (5.02 - 5.0) / 2
  EXPECT_NEAR(run.q[5][0], 5.04, 1e-12);  // the spike to 9 is replaced by 2 * 5.03 - 5.02
  EXPECT_EQ(run.q[6][0], 5.05);           // tested at j = 2 against 5.03 + 2 * 0.01
  EXPECT_EQ(run.rejected, 3);
  EXPECT_EQ(run.relocks, 0);
}

TEST(MeasurementGateTest, SetInitialMotionMakesTickZeroTested) {
  std::vector<Eigen::VectorXd> samples(5, Eigen::VectorXd::Constant(1, 2.0));
  samples[0][0] = 3.0;  // a spike at tick 0
  const std::vector<Eigen::VectorXd> initial = {Eigen::VectorXd::Constant(1, 2.0), Eigen::VectorXd::Zero(1),
                                                Eigen::VectorXd::Zero(1)};
  const GateRun run = RunGate(samples, GateParams(), &initial);
  EXPECT_EQ(run.q[0][0], 2.0);
  EXPECT_EQ(run.rejected, 1);
  DiagramBuilder builder;
  auto& source = builder.Add<ScriptedPositions>("sensor", std::vector<Eigen::VectorXd>(2, Eigen::Vector2d(0, 0)));
  auto& added = builder.Add<MeasurementGate>("gate", 2, GateParams(), kDt);
  builder.Connect(source.output("q"), added.input("q"));
  const Diagram diagram = builder.Build();
  auto context = diagram.CreateContext();
  EXPECT_THROWS_MESSAGE(
      added.SetInitialMotion(*context, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(3)),
      std::invalid_argument, "SetInitialMotion", "2 entries");
  EXPECT_THROWS_MESSAGE(
      added.SetInitialMotion(*context, Eigen::Vector2d(kNaN, 0), Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()),
      std::invalid_argument, "finite");
}

TEST(MeasurementGateTest, AllOutputsFeedThroughFromQ) {
  const MeasurementGate gate(3, GateParams(), kDt);
  ASSERT_EQ(gate.num_outputs(), 3);
  EXPECT_EQ(gate.output_name(2), "sample_trusted");
  for (int i = 0; i < 3; ++i) EXPECT_EQ(gate.output_dependencies(i), std::vector<int>{0}) << gate.output_name(i);
  EXPECT_EQ(gate.output_size(0), 3);
  EXPECT_EQ(gate.output_size(1), 1);
  EXPECT_EQ(gate.output_size(2), 1);
  EXPECT_EQ(gate.update_period_sec(), kDt);
}

TEST(MeasurementGateTest, TicksWithFaultsAllocateNothing) {
  constexpr int kTicks = 300;
  auto samples = TwoJointQuadratic(kTicks + 1);
  for (int k = 0; k < kTicks; k += 7) samples[k] = Eigen::Vector2d(kNaN, kInf);
  for (int k = 3; k < kTicks; k += 11) samples[k][0] += 1.0;
  for (int k = 100; k < 130; ++k) samples[k][1] = kNaN;  // a dropout past the limit: hold and relock
  DiagramBuilder builder;
  auto& source = builder.Add<ScriptedPositions>("sensor", samples);
  auto& gate = builder.Add<MeasurementGate>("gate", 2, GateParams(), kDt);
  builder.Connect(source.output("q"), gate.input("q"));
  // A learner reading "sample_trusted", so that the trust output is evaluated every tick.
  auto& estimator = builder.Add<FiniteDifferenceEstimator>("finite_difference", 2, kDt);
  auto& offset = builder.Add<OffsetAdapter>("offset", 2, 0.5, 1.0, kDt, /*reads_sample_trusted=*/true);
  builder.Connect(gate.output("q"), estimator.input("q"));
  builder.Connect(estimator.output("qdot"), offset.input("qdd_desired"));
  builder.Connect(estimator.output("qdd_actual"), offset.input("qdd_actual"));
  builder.Connect(gate.output("sample_trusted"), offset.input("sample_trusted"));
  const Diagram diagram = builder.Build();
  Simulator simulator(diagram);
  simulator.Initialize();
  std::int64_t allocations = 0;
  {
    idlearn::testing::ScopedAllocationCounter counter;
    for (int k = 0; k < kTicks; ++k) simulator.Step();
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_GT(gate.RejectedSamples(simulator.context()), 60);  // the faulty ticks did run the replacement paths
  EXPECT_GE(gate.Relocks(simulator.context()), 1);
  EXPECT_TRUE(simulator.context().output(gate.output("q")).allFinite());
  EXPECT_GT(offset.UntrustedSamples(simulator.context()), 60);
  EXPECT_EQ(offset.RejectedSamples(simulator.context()), 0);
}

/// The ticks whose "sample_trusted" was 0.
std::set<int> UntrustedTicks(const GateRun& run) {
  std::set<int> ticks;
  for (std::size_t k = 0; k < run.trusted.size(); ++k) {
    EXPECT_TRUE(run.trusted[k] == 0.0 || run.trusted[k] == 1.0) << "tick " << k;
    if (run.trusted[k] == 0.0) ticks.insert(static_cast<int>(k));
  }
  return ticks;
}

/// {first, ..., last}.
std::set<int> Ticks(int first, int last) {
  std::set<int> ticks;
  for (int k = first; k <= last; ++k) ticks.insert(k);
  return ticks;
}

std::set<int> Union(std::set<int> a, const std::set<int>& b) {
  a.insert(b.begin(), b.end());
  return a;
}

TEST(MeasurementGateTest, EveryTickIsTrustedOnCleanMotionFromAnInitialMotion) {
  const auto samples = TwoJointQuadratic(50);
  const std::vector<Eigen::VectorXd> initial = {samples[0], Eigen::Vector2d(-1.2, 0.4), Eigen::Vector2d(5.0, -1.6)};
  EXPECT_EQ(UntrustedTicks(RunGate(samples, GateParams(), &initial)), std::set<int>{});
  // Without it the first two samples are accepted untested: the stencils of ticks 0..3 hold one of them.
  EXPECT_EQ(UntrustedTicks(RunGate(samples, GateParams())), Ticks(0, 3));
}

TEST(MeasurementGateTest, AReplacedSampleMakesTheThreeStencilsThatHoldItUntrusted) {
  const auto clean = TwoJointQuadratic(40);
  const std::vector<Eigen::VectorXd> initial = {clean[0], Eigen::Vector2d(-1.2, 0.4), Eigen::Vector2d(5.0, -1.6)};
  auto samples = clean;
  samples[10] = Eigen::Vector2d(kNaN, 0.0);
  samples[25][1] += 1.0;                                                   // a spike
  for (int k = 30; k < 33; ++k) samples[k] = Eigen::Vector2d(kInf, kInf);  // a burst of 3
  const GateRun run = RunGate(samples, GateParams(), &initial);
  EXPECT_EQ(run.rejected, 5);
  EXPECT_EQ(UntrustedTicks(run), Union(Union(Ticks(10, 12), Ticks(25, 27)), Ticks(30, 34)));
}

TEST(MeasurementGateTest, ARelockAndTheUntestedSampleAfterItAreNotTrustedInAnyStencil) {
  constexpr int kLimit = 3;
  const auto clean = TwoJointQuadratic(40);
  const std::vector<Eigen::VectorXd> initial = {clean[0], Eigen::Vector2d(-1.2, 0.4), Eigen::Vector2d(5.0, -1.6)};
  auto samples = clean;
  for (int k = 10; k < 17; ++k) samples[k] = Eigen::Vector2d(kNaN, kNaN);  // replaced 10..16
  for (int k = 17; k < 40; ++k) samples[k] += Eigen::Vector2d(0.2, 0.0);   // relock at 17 onto a step
  const GateRun run = RunGate(samples, GateParams(10.0, 0.0, kLimit), &initial);
  EXPECT_EQ(run.relocks, 1);
  // 17 relocks, 18 is accepted untested, 19 is the first tested sample: the stencil of 21 is the first
  // of three vouched samples.
  EXPECT_EQ(UntrustedTicks(run), Ticks(10, 20));
}

TEST(MeasurementGateTest, ATrustedTicksStencilHoldsMeasuredSamplesOnly) {
  // Seeded faults of every kind: at every trusted tick the second difference of the gated output is the
  // measured one (the three samples passed bit for bit), and the fault output is 0 over the stencil.
  constexpr int kTicks = 400;
  const auto clean = TwoJointQuadratic(kTicks);
  const std::vector<Eigen::VectorXd> initial = {clean[0], Eigen::Vector2d(-1.2, 0.4), Eigen::Vector2d(5.0, -1.6)};
  auto samples = clean;
  std::mt19937 random(7);
  std::uniform_int_distribution<int> kind(0, 19);
  for (int k = 0; k < kTicks; ++k) {
    switch (kind(random)) {
      case 0:
        samples[k][0] = kNaN;
        break;
      case 1:
        samples[k][1] += 0.5;
        break;
      case 2:
        for (int j = k; j < std::min(k + 8, kTicks); ++j) samples[j] = Eigen::Vector2d(kNaN, kNaN);  // past M
        k += 8;
        break;
      default:
        break;
    }
  }
  const GateRun run = RunGate(samples, GateParams(10.0, 0.0, 5), &initial);
  EXPECT_GE(run.relocks, 1);
  int trusted = 0;
  for (int k = 2; k < kTicks; ++k) {
    if (run.trusted[k] == 0.0) continue;
    ++trusted;
    EXPECT_EQ(run.fault[k] + run.fault[k - 1] + run.fault[k - 2], 0.0) << "tick " << k;
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(run.q[k][i] - 2.0 * run.q[k - 1][i] + run.q[k - 2][i],
                samples[k][i] - 2.0 * samples[k - 1][i] + samples[k - 2][i])
          << "tick " << k;
    }
  }
  EXPECT_GT(trusted, kTicks / 3);
  EXPECT_LT(trusted, kTicks - static_cast<int>(run.rejected));
}

TEST(MeasurementGateTest, InvalidParametersAreNamedWithTheirRange) {
  EXPECT_THROWS_MESSAGE(MeasurementGate(0, GateParams(), kDt), std::invalid_argument, "num_joints", ">= 1");
  for (const double period : {0.0, -kDt, kNaN, kInf}) {
    EXPECT_THROWS_MESSAGE(MeasurementGate(2, GateParams(), period), std::invalid_argument, "period_sec",
                          "finite and > 0");
  }
  for (const double a : {0.0, -1.0, kNaN, kInf}) {
    EXPECT_THROWS_MESSAGE(MeasurementGate(2, GateParams(a), kDt), std::invalid_argument, "max_acceleration",
                          "finite and > 0");
  }
  for (const double delta : {-1e-3, kNaN, kInf}) {
    EXPECT_THROWS_MESSAGE(MeasurementGate(2, GateParams(10.0, delta), kDt), std::invalid_argument, "noise_allowance",
                          "finite and >= 0");
  }
  for (const int limit : {0, -3, MeasurementGate::kMaxConsecutiveReplacements + 1}) {
    EXPECT_THROWS_MESSAGE(MeasurementGate(2, GateParams(10.0, 0.0, limit), kDt), std::invalid_argument,
                          "max_consecutive_replacements", "[1, 1000000]", std::to_string(limit));
  }
  EXPECT_NO_THROW(MeasurementGate(2, GateParams(10.0, 0.0, MeasurementGate::kMaxConsecutiveReplacements), kDt));
}

/// A configuration with a gate and faults, as a scenario's config holds them.
struct GateConfig {
  MeasurementGate::Params gate;
  SensorFaultInjector::Params faults;
};

ConfigSchema<GateConfig> GateSchema() {
  ConfigSchema<GateConfig> schema;
  AddMeasurementGateKeys<GateConfig>(schema, [](GateConfig& c) -> MeasurementGate::Params& { return c.gate; });
  AddSensorFaultKeys<GateConfig>(schema, [](GateConfig& c) -> SensorFaultInjector::Params& { return c.faults; });
  return schema;
}

TEST(MeasurementGateConfigKeysTest, KeysSetTheParamsAndRejectValuesOutsideTheirRange) {
  const ConfigSchema<GateConfig> schema = GateSchema();
  GateConfig config;
  EXPECT_FALSE(config.gate.enabled);  // off by default: scenarios run as without the gate
  EXPECT_FALSE(config.faults.InjectsFaults());
  EXPECT_EQ(schema.KeyNames(),
            (std::vector<std::string>{"gate.enabled", "gate.max_acceleration", "gate.noise_allowance",
                                      "gate.max_consecutive_replacements", "faults.nan_probability",
                                      "faults.spike_probability", "faults.spike_size", "faults.dropout_probability",
                                      "faults.dropout_ticks", "faults.dropout_holds"}));
  schema.Find("gate.enabled")->set(config, "true", "k");
  schema.Find("gate.max_acceleration")->set(config, "25", "k");
  schema.Find("gate.noise_allowance")->set(config, "0", "k");
  schema.Find("gate.max_consecutive_replacements")->set(config, "7", "k");
  schema.Find("faults.spike_probability")->set(config, "0.01", "k");
  schema.Find("faults.dropout_ticks")->set(config, "20", "k");
  EXPECT_TRUE(config.gate.enabled);
  EXPECT_EQ(config.gate.max_acceleration, 25.0);
  EXPECT_EQ(config.gate.noise_allowance, 0.0);
  EXPECT_EQ(config.gate.max_consecutive_replacements, 7);
  EXPECT_EQ(config.faults.spike_probability, 0.01);
  EXPECT_EQ(config.faults.dropout_ticks, 20);
  EXPECT_TRUE(config.faults.InjectsFaults());
  EXPECT_NO_THROW(schema.Validate(config, "s.yaml"));
  // Every value the keys accept constructs the blocks.
  EXPECT_NO_THROW(MeasurementGate(2, config.gate, kDt));
  EXPECT_NO_THROW(SensorFaultInjector(2, config.faults, kDt));

  EXPECT_THROWS_MESSAGE(schema.Find("gate.max_acceleration")->set(config, "0", "s.yaml: key 'gate.max_acceleration'"),
                        ConfigError, "gate.max_acceleration", "(0, inf)");
  EXPECT_THROWS_MESSAGE(schema.Find("gate.noise_allowance")->set(config, "-1e-3", "s.yaml: key 'gate.noise_allowance'"),
                        ConfigError, "gate.noise_allowance", "[0, inf)");
  EXPECT_THROWS_MESSAGE(schema.Find("gate.max_consecutive_replacements")
                            ->set(config, "0", "s.yaml: key 'gate.max_consecutive_replacements'"),
                        ConfigError, "gate.max_consecutive_replacements", "[1, 1000000]");
  EXPECT_THROWS_MESSAGE(
      schema.Find("faults.nan_probability")->set(config, "1.5", "s.yaml: key 'faults.nan_probability'"), ConfigError,
      "faults.nan_probability", "[0, 1]");
  config.faults.spike_size = 0.0;
  EXPECT_THROWS_MESSAGE(schema.Validate(config, "s.yaml"), ConfigError, "s.yaml", "faults.spike_size",
                        "faults.spike_probability");
}

}  // namespace
}  // namespace idlearn
