// The measurement gate in the planar study's control loop (CONST controller, figure eight, 5 s): with
// sensor faults (NaN bursts, dropouts, +-1 m spikes, an infinity) the loop without the gate fails or
// tracks badly; with the gate, whose "sample_trusted" tells the GP which ticks to learn from, it runs
// through and tracks within 2x of the fault-free run.

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <exception>
#include <iostream>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "blocks/adder.h"
#include "blocks/finite_difference_estimator.h"
#include "blocks/framework/context.h"
#include "blocks/framework/diagram.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/simulator.h"
#include "blocks/gaussian_process_error_model.h"
#include "blocks/measurement_gate.h"
#include "blocks/models/diagonal_inertia_model.h"
#include "blocks/noise_injector.h"
#include "blocks/offset_adapter.h"
#include "blocks/rbd_feedforward.h"
#include "blocks/sensor_fault_injector.h"
#include "blocks/sinusoidal_trajectory.h"
#include "blocks/tracking_policy.h"
#include "diagrams/measured_positions.h"
#include "plants/planar_point_mass_plant.h"

namespace idlearn {
namespace {

constexpr double kDt = 0.01;  // the planar study's control period
constexpr int kTicks = 500;   // 5 s: one figure eight
constexpr int kJoints = 2;
constexpr double kNoiseStd = 1e-4;  // the planar study's position noise [m]

using Fault = SensorFaultInjector::ScheduledFault;
using Kind = SensorFaultInjector::FaultKind;

struct LoopOutcome {
  bool finished = false;      // ran all ticks with a finite plant state
  std::string failure;        // what stopped it otherwise
  double mean_error_m = 0.0;  // mean over ticks and joints of |q_ref - q| (true q)
  std::int64_t gate_rejected = 0;
  std::int64_t gate_relocks = 0;
  std::int64_t learner_rejected = 0;       // non-finite samples the offset adapter and the GP refused
  std::int64_t offset_untrusted = 0;       // ticks the offset adapter did not learn from ("sample_trusted" 0)
  std::int64_t gp_untrusted = 0;           // ticks the GP formed no point for
  std::set<std::int64_t> untrusted_ticks;  // ticks whose "sample_trusted" output was 0
  std::set<std::int64_t> replaced_ticks;   // ticks whose "fault" output was 1
};

/// Which learners read the gate's "sample_trusted".
enum class TrustWiring { kNone, kGp, kGpAndOffset };

/// The controller: policy gains and whether the GP error model feeds forward too (GP+CONST).
struct Controller {
  double kp = 0.0;  // the planar study's feedforward policy
  double kd = 0.0;
  bool gp = false;
  std::string Name() const {
    return std::string(gp ? "GP+CONST" : "CONST") +
           (kp > 0.0 ? " with kp " + std::to_string(static_cast<int>(kp)) : "");
  }
};

/// The planar study's GP settings (PlanarConfig's defaults).
GaussianProcessErrorModel::Params PlanarGp() {
  GaussianProcessErrorModel::Params gp;
  gp.hyperparameters.smoothing = 0.5;
  gp.hyperparameters.step_size = 1.0;
  gp.hyperparameters.lower.noise_std = 1e-2;
  gp.initial = GpHyperparameters{10.0, 3.0, 1.0};
  return gp;
}

/// The planar CONST (or GP+CONST) loop (as the planar scenario builds it, with the planar study's defaults) with
/// sensor faults after the position noise and, if `gate_params` is set (with enabled true), a MeasurementGate after
/// them whose "sample_trusted" the learners of `wiring` read (by default the GP: see docs/measurement_gate.md for why
/// not the offset adapter).
LoopOutcome RunLoop(const SensorFaultInjector::Params& faults, const MeasurementGate::Params* gate_params,
                    const Controller& controller = {}, TrustWiring wiring = TrustWiring::kGp) {
  const bool trust = gate_params != nullptr && wiring != TrustWiring::kNone;
  const bool offset_trust = gate_params != nullptr && wiring == TrustWiring::kGpAndOffset;
  DiagramBuilder builder;
  auto& trajectory = builder.Add<SinusoidalTrajectory>("reference", SinusoidalTrajectory::PlanarFigureEight());
  auto& plant = builder.Add<PlanarPointMassPlant>("plant", PlanarPointMassPlant::Params{});
  auto& noise = builder.Add<NoiseInjector>("position_noise", NoiseInjector::GaussianNoise(kJoints, kNoiseStd));
  auto& estimator = builder.Add<FiniteDifferenceEstimator>("finite_difference", kJoints, kDt);
  auto& policy = builder.Add<TrackingPolicy>("policy", kJoints, controller.kp, controller.kd);
  auto model = std::make_shared<DiagonalInertiaModel>(Eigen::VectorXd::Constant(kJoints, 2.5));
  auto& feedforward = builder.Add<RbdFeedforward>("rbd_feedforward", model);
  auto& offset = builder.Add<OffsetAdapter>("offset", kJoints, 0.5, 1.0, kDt, /*reads_sample_trusted=*/offset_trust);
  auto& torque = builder.Add<Adder>("torque", controller.gp ? 3 : 2, kJoints);
  builder.Connect(plant.output("q"), noise.input("signal"));
  MeasurementGate::Params gate_settings;  // disabled unless given
  if (gate_params != nullptr) gate_settings = *gate_params;
  const MeasuredPositions measured_positions =
      AddMeasuredPositions(builder, noise.output("corrupted"), kJoints, faults, gate_settings, kDt);
  const OutputPort measured = measured_positions.q;
  MeasurementGate* gate = measured_positions.gate;
  builder.Connect(measured, estimator.input("q"));
  builder.Connect(trajectory.output("q_ref"), policy.input("q_ref"));
  builder.Connect(trajectory.output("qdot_ref"), policy.input("qdot_ref"));
  builder.Connect(trajectory.output("qdd_ref"), policy.input("qdd_ref"));
  builder.Connect(measured, policy.input("q"));
  builder.Connect(estimator.output("qdot"), policy.input("qdot"));
  builder.Connect(measured, feedforward.input("q"));
  builder.Connect(estimator.output("qdot"), feedforward.input("qdot"));
  builder.Connect(policy.output("qdd_desired"), feedforward.input("qdd_desired"));
  builder.Connect(policy.output("qdd_desired"), offset.input("qdd_desired"));
  builder.Connect(estimator.output("qdd_actual"), offset.input("qdd_actual"));
  builder.Connect(feedforward.output("tau_rbd"), torque.input("u0"));
  builder.Connect(offset.output("w"), torque.input("u1"));
  GaussianProcessErrorModel* gp = nullptr;
  if (controller.gp) {
    GaussianProcessErrorModel::Params gp_params = PlanarGp();
    gp_params.reads_sample_trusted = trust;
    gp = &builder.Add<GaussianProcessErrorModel>("gp", model, gp_params, kDt);
    builder.Connect(measured, gp->input("q"));
    builder.Connect(estimator.output("qdot"), gp->input("qdot"));
    builder.Connect(policy.output("qdd_desired"), gp->input("qdd_desired"));
    builder.Connect(estimator.output("qdd_actual"), gp->input("qdd_actual"));
    builder.Connect(torque.output("sum"), gp->input("tau"));
    builder.Connect(gp->output("psi"), torque.input("u2"));
    if (trust) builder.Connect(gate->output("sample_trusted"), gp->input("sample_trusted"));
  }
  if (offset_trust) builder.Connect(gate->output("sample_trusted"), offset.input("sample_trusted"));
  builder.Connect(torque.output("sum"), plant.input("tau"));
  const Diagram diagram = builder.Build();

  Simulator simulator(diagram);
  Context& context = simulator.context();
  Eigen::VectorXd q0(kJoints), qdot0(kJoints), qdd0(kJoints);
  SinusoidalTrajectory::PlanarFigureEight().Evaluate(0.0, q0, qdot0, qdd0);
  plant.SetState(context, q0, qdot0);
  estimator.SetInitialMotion(context, q0, qdot0, qdd0);
  if (gate != nullptr) gate->SetInitialMotion(context, q0, qdot0, qdd0);
  context.SetRandomSeed(1);

  LoopOutcome outcome;
  double error_sum = 0.0;
  int ticks = 0;
  bool finite = true;
  simulator.AddMonitor([&](const Context& c) {
    if (ticks >= kTicks) return;  // ticks 0..kTicks-1, as the planar metrics
    const auto error = c.output(trajectory.output("q_ref")) - c.output(plant.output("q"));
    if (!error.allFinite()) finite = false;
    error_sum += error.cwiseAbs().sum() / kJoints;
    ++ticks;
    if (gate != nullptr && c.output(gate->output("fault"))[0] != 0.0) outcome.replaced_ticks.insert(c.tick());
    if (gate != nullptr && c.output(gate->output("sample_trusted"))[0] == 0.0) outcome.untrusted_ticks.insert(c.tick());
  });
  try {
    simulator.Initialize();
    for (int k = 0; k < kTicks && finite; ++k) simulator.Step();
    outcome.finished = finite;
    if (!finite) outcome.failure = "non-finite plant state";
  } catch (const std::exception& e) {
    outcome.failure = e.what();
  }
  outcome.mean_error_m = error_sum / ticks;
  if (gate != nullptr) {
    outcome.gate_rejected = gate->RejectedSamples(context);
    outcome.gate_relocks = gate->Relocks(context);
  }
  outcome.learner_rejected = offset.RejectedSamples(context) + (gp != nullptr ? gp->RejectedSamples(context) : 0);
  outcome.offset_untrusted = offset.UntrustedSamples(context);
  outcome.gp_untrusted = gp != nullptr ? gp->UntrustedSamples(context) : 0;
  return outcome;
}

MeasurementGate::Params PlanarGate() {
  MeasurementGate::Params params;
  params.enabled = true;
  params.max_acceleration = 50.0;          // m/s^2 (the default): ~40x the figure eight's 1.3 m/s^2
  params.noise_allowance = 5 * kNoiseStd;  // m
  params.max_consecutive_replacements = 10;
  return params;
}

/// NaN bursts and dropouts (one longer than the gate's limit, one frozen), an infinity and +-1 m spikes.
SensorFaultInjector::Params AllFaults() {
  SensorFaultInjector::Params faults;
  faults.scheduled = {
      Fault{Kind::kNaN, 50, 1, -1, 0.0},       // one lost sample
      Fault{Kind::kNaN, 120, 5, -1, 0.0},      // a NaN burst
      Fault{Kind::kNaN, 200, 25, 0, 0.0},      // a dropout of one joint past the gate's limit
      Fault{Kind::kHold, 300, 8, -1, 0.0},     // a frozen sensor
      Fault{Kind::kInfinity, 400, 1, 1, 0.0},  // an infinite reading
  };
  for (const std::int64_t tick : {80, 160, 250, 340, 430})
    faults.scheduled.push_back(Fault{Kind::kSpike, tick, 1, 0, 1.0});
  for (const std::int64_t tick : {90, 270, 460}) faults.scheduled.push_back(Fault{Kind::kSpike, tick, 1, 1, -1.0});
  return faults;
}

/// The faults of AllFaults() the gate bridges without losing its lock: no dropout longer than its limit,
/// no frozen sensor (an 8-tick NaN dropout instead).
SensorFaultInjector::Params FaultsWithinTheLimit() {
  SensorFaultInjector::Params faults;
  for (const Fault& fault : AllFaults().scheduled) {
    if (fault.kind == Kind::kHold) continue;
    faults.scheduled.push_back(fault);
    if (fault.num_ticks > PlanarGate().max_consecutive_replacements) faults.scheduled.back().num_ticks = 8;
  }
  return faults;
}

/// Only the +-1 m spikes of AllFaults() (no NaN: the loop without a gate runs through).
SensorFaultInjector::Params SpikesOnly() {
  SensorFaultInjector::Params faults;
  for (const Fault& fault : AllFaults().scheduled) {
    if (fault.kind == Kind::kSpike) faults.scheduled.push_back(fault);
  }
  return faults;
}

TEST(MeasurementGateEndToEndTest, TheGateIsTransparentWithoutFaults) {
  const MeasurementGate::Params gate = PlanarGate();
  for (const Controller& controller : {Controller{}, Controller{0.0, 0.0, true}}) {
    const LoopOutcome without = RunLoop({}, nullptr, controller);
    const LoopOutcome with = RunLoop({}, &gate, controller);
    ASSERT_TRUE(without.finished) << without.failure;
    ASSERT_TRUE(with.finished) << with.failure;
    EXPECT_EQ(with.gate_rejected, 0) << controller.Name();  // no false alarm on noisy, friction-jerked motion
    EXPECT_EQ(with.mean_error_m, without.mean_error_m) << controller.Name();  // every sample passed bit for bit
    EXPECT_TRUE(with.untrusted_ticks.empty()) << controller.Name();           // and was learned from
    EXPECT_EQ(with.offset_untrusted + with.gp_untrusted, 0) << controller.Name();
    EXPECT_LT(without.mean_error_m, 0.05) << controller.Name();
  }
}

/// "clean e, without the gate e or failed: ..., with the gate e (n replaced, r relocks)".
std::string Describe(const LoopOutcome& clean, const LoopOutcome& without, const LoopOutcome& with) {
  return "mean |q_ref - q| [m]: clean " + std::to_string(clean.mean_error_m) + ", without the gate " +
         (without.finished ? std::to_string(without.mean_error_m) : "failed: " + without.failure) + ", with the gate " +
         std::to_string(with.mean_error_m) + " (" + std::to_string(with.gate_rejected) + " replaced, " +
         std::to_string(with.gate_relocks) + " relocks)";
}

/// Every non-finite or spiked tick of `faults` was replaced, and each replaced tick counted once.
void ExpectFaultyTicksReplaced(const SensorFaultInjector::Params& faults, const LoopOutcome& with) {
  for (const Fault& fault : faults.scheduled) {
    if (fault.kind == Kind::kHold) continue;
    for (std::int64_t k = fault.first_tick; k < fault.first_tick + fault.num_ticks; ++k) {
      EXPECT_EQ(with.replaced_ticks.count(k), 1u) << "tick " << k << " was not replaced";
    }
  }
  EXPECT_EQ(with.gate_rejected, static_cast<std::int64_t>(with.replaced_ticks.size()));
  EXPECT_EQ(with.learner_rejected, 0);  // nothing non-finite reached the learners
}

/// The GP (if any, and the offset adapter if `offset_reads_trust`) skipped exactly the ticks the gate did
/// not vouch for, each counted once, and those include every replaced tick and the two after it (the
/// ticks whose stencil holds it).
void ExpectUntrustedTicksSkipped(const LoopOutcome& with, bool gp, bool offset_reads_trust = false) {
  const auto untrusted = static_cast<std::int64_t>(with.untrusted_ticks.size());
  EXPECT_EQ(with.offset_untrusted, offset_reads_trust ? untrusted : 0);
  EXPECT_EQ(with.gp_untrusted, gp ? untrusted : 0);
  for (const std::int64_t k : with.replaced_ticks) {
    for (std::int64_t s = k; s < std::min<std::int64_t>(k + 3, kTicks); ++s) {
      EXPECT_EQ(with.untrusted_ticks.count(s), 1u) << "tick " << s << " holds the replaced sample of tick " << k;
    }
  }
}

TEST(MeasurementGateEndToEndTest, WithFaultsTheConstLoopFailsWithoutTheGateAndTracksWithIt) {
  const MeasurementGate::Params gate = PlanarGate();
  const LoopOutcome clean = RunLoop({}, nullptr);
  const LoopOutcome without = RunLoop(AllFaults(), nullptr);
  const LoopOutcome with = RunLoop(AllFaults(), &gate);
  std::cout << "CONST, all faults: " << Describe(clean, without, with) << ", " << with.untrusted_ticks.size()
            << " untrusted\n";
  ASSERT_TRUE(clean.finished) << clean.failure;
  EXPECT_FALSE(without.finished) << "without the gate the NaN samples did no harm: " << without.mean_error_m;
  ASSERT_TRUE(with.finished) << with.failure;
  EXPECT_LT(with.mean_error_m, 2.0 * clean.mean_error_m);
  // More ticks are replaced than were faulty: the frozen sensor's once the motion moves away from it,
  // and real samples of the controller's reaction to the relock that exceed max_acceleration.
  ExpectFaultyTicksReplaced(AllFaults(), with);
  ExpectUntrustedTicksSkipped(with, false);
  EXPECT_EQ(with.gate_relocks, 1);  // the 25-tick dropout
}

TEST(MeasurementGateEndToEndTest, WithFaultsTheGpConstLoopFailsWithoutTheGateAndSurvivesWithIt) {
  const MeasurementGate::Params gate = PlanarGate();
  const Controller gp_const{0.0, 0.0, true};
  const LoopOutcome clean = RunLoop({}, nullptr, gp_const);
  const LoopOutcome without = RunLoop(FaultsWithinTheLimit(), nullptr, gp_const);
  const LoopOutcome with = RunLoop(FaultsWithinTheLimit(), &gate, gp_const);
  std::cout << "GP+CONST, faults within the gate's limit: " << Describe(clean, without, with) << ", "
            << with.untrusted_ticks.size() << " untrusted\n";
  ASSERT_TRUE(clean.finished) << clean.failure;
  EXPECT_FALSE(without.finished) << "without the gate the NaN samples did no harm: " << without.mean_error_m;
  ASSERT_TRUE(with.finished) << with.failure;
  EXPECT_LT(with.mean_error_m, 2.0 * clean.mean_error_m);
  ExpectFaultyTicksReplaced(FaultsWithinTheLimit(), with);
  ExpectUntrustedTicksSkipped(with, true);
  EXPECT_EQ(with.gate_relocks, 0);
}

TEST(MeasurementGateEndToEndTest, WithADropoutPastTheLimitAndAFrozenSensorGpConstTracksBySkippingUntrustedTicks) {
  const MeasurementGate::Params gate = PlanarGate();
  const Controller gp_const{0.0, 0.0, true};
  const LoopOutcome clean = RunLoop({}, nullptr, gp_const);
  // A dropout past the limit and a frozen sensor end in a jump of the gated position (the relock or the
  // motion the freeze hid), whose one- or two-tick acceleration burst a learner must not take as measured.
  const LoopOutcome learning_from_all = RunLoop(AllFaults(), &gate, gp_const, TrustWiring::kNone);
  const LoopOutcome all = RunLoop(AllFaults(), &gate, gp_const);
  std::cout << "GP+CONST, all faults: clean " << clean.mean_error_m << ", with the gate, learning from every tick "
            << learning_from_all.mean_error_m << ", learning from trusted ticks only " << all.mean_error_m << " ("
            << all.gate_rejected << " replaced, " << all.gate_relocks << " relocks, " << all.untrusted_ticks.size()
            << " untrusted)\n";
  ASSERT_TRUE(clean.finished) << clean.failure;
  ASSERT_TRUE(learning_from_all.finished) << learning_from_all.failure;
  ASSERT_TRUE(all.finished) << all.failure;
  ExpectFaultyTicksReplaced(AllFaults(), all);
  ExpectUntrustedTicksSkipped(all, true);
  EXPECT_EQ(all.gate_relocks, 1);
  EXPECT_GT(learning_from_all.mean_error_m, 2.0 * clean.mean_error_m);  // the harm the trust output removes
  EXPECT_LT(all.mean_error_m, 2.0 * clean.mean_error_m);
}

TEST(MeasurementGateEndToEndTest, HoldingTheOffsetOnUntrustedTicksOpensTheOnlyFeedbackOfTheFeedforwardLoop) {
  // With the study's feedforward policy (kp = kd = 0) the offset is the loop's only feedback: with eta = 0.5
  // and beta = 1, w = eta / dt (v_d - v) + const, as the estimated accelerations telescope. A skipped tick
  // drops its share of that sum for good (a lasting velocity error, which the position integrates), and a
  // skipped run holds w while the loop is open; learning from the replaced ticks keeps the sum exact.
  const MeasurementGate::Params gate = PlanarGate();
  for (const Controller& controller : {Controller{}, Controller{0.0, 0.0, true}}) {
    const LoopOutcome clean = RunLoop({}, nullptr, controller);
    const LoopOutcome gp_skips = RunLoop(AllFaults(), &gate, controller, TrustWiring::kGp);
    const LoopOutcome both_skip = RunLoop(AllFaults(), &gate, controller, TrustWiring::kGpAndOffset);
    std::cout << controller.Name() << ", all faults: clean " << clean.mean_error_m
              << ", offset learning from every tick " << gp_skips.mean_error_m << ", offset skipping untrusted ticks "
              << both_skip.mean_error_m << "\n";
    ASSERT_TRUE(gp_skips.finished && both_skip.finished) << gp_skips.failure << both_skip.failure;
    ExpectUntrustedTicksSkipped(both_skip, controller.gp, true);
    EXPECT_LT(gp_skips.mean_error_m, 2.0 * clean.mean_error_m) << controller.Name();
    EXPECT_GT(both_skip.mean_error_m, 2.0 * gp_skips.mean_error_m) << controller.Name();
  }
}

TEST(MeasurementGateEndToEndTest, SpikesRuinTrackingWithoutTheGateAndAreRemovedByIt) {
  const MeasurementGate::Params gate = PlanarGate();
  for (const Controller& controller : {Controller{}, Controller{25.0, 10.0, false}, Controller{0.0, 0.0, true}}) {
    const LoopOutcome clean = RunLoop({}, nullptr, controller);
    const LoopOutcome without = RunLoop(SpikesOnly(), nullptr, controller);
    const LoopOutcome with = RunLoop(SpikesOnly(), &gate, controller);
    std::cout << controller.Name() << ": mean |q_ref - q| [m]: clean " << clean.mean_error_m << ", spikes without gate "
              << without.mean_error_m << ", with gate " << with.mean_error_m << " (" << with.untrusted_ticks.size()
              << " untrusted)\n";
    ASSERT_TRUE(clean.finished && without.finished && with.finished)
        << clean.failure << without.failure << with.failure;
    // With feedback the spikes reach the torque directly, and the GP learns from their labels; with the
    // study's feedforward policy and CONST alone only through w, whose step and counter-step (the second
    // differences of a spike telescope) hurt far less.
    const double harm = controller.kp > 0.0 || controller.gp ? 3.0 : 1.0;
    EXPECT_GT(without.mean_error_m, harm * clean.mean_error_m) << controller.Name();
    EXPECT_LT(with.mean_error_m, 2.0 * clean.mean_error_m) << controller.Name();
    EXPECT_EQ(with.gate_rejected, 8) << controller.Name();
    EXPECT_EQ(with.gate_relocks, 0) << controller.Name();
    ExpectUntrustedTicksSkipped(with, controller.gp);
    EXPECT_EQ(with.untrusted_ticks.size(), 3u * 8u) << controller.Name();  // each spike is in 3 stencils
  }
}

}  // namespace
}  // namespace idlearn
