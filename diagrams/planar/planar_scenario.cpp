#include "diagrams/planar/planar_scenario.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ostream>
#include <vector>

#include "blocks/adder.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/logged_simulation.h"
#include "blocks/models/diagonal_inertia_model.h"
#include "blocks/rbd_feedforward.h"
#include "blocks/tracking_policy.h"
#include "diagrams/divergence_watch.h"
#include "diagrams/learning_rate_schedule_wiring.h"
#include "diagrams/measured_positions.h"
#include "diagrams/motion_estimator_choice.h"
#include "diagrams/rejected_sample_ticks.h"
#include "diagrams/run_status.h"
#include "solvers/means_by_tenth.h"
#include "solvers/running_abs_statistics.h"

namespace idlearn {
namespace {
constexpr int kJoints = 2;
}

PlanarScenario::PlanarScenario(const PlanarConfig& config) : config_(config) {
  const double dt = config.control_period_sec;
  DiagramBuilder builder;
  auto& trajectory = builder.Add<SinusoidalTrajectory>("reference", SinusoidalTrajectory::PlanarFigureEight());
  auto& plant = builder.Add<PlanarPointMassPlant>("plant", config.plant);
  auto& noise = builder.Add<NoiseInjector>("position_noise", NoiseInjector::GaussianNoise(kJoints, config.noise_std));
  MotionEstimator& estimator = AddMotionEstimator(builder, kJoints, dt, config.estimator);
  auto& policy = builder.Add<TrackingPolicy>("policy", kJoints, config.policy_kp, config.policy_kd);
  auto model = std::make_shared<DiagonalInertiaModel>(Eigen::VectorXd::Constant(kJoints, config.model_mass_kg));
  auto& feedforward = builder.Add<RbdFeedforward>("rbd_feedforward", model);
  const bool use_offset = config.variant != ControllerVariant::kNone;
  const bool use_gp = config.variant == ControllerVariant::kGpConst;
  auto& torque = builder.Add<Adder>("torque", 1 + (use_offset ? 1 : 0) + (use_gp ? 1 : 0), kJoints);
  // The measured positions the controller sees: the noisy encoder, optionally with injected sensor faults
  // and behind the measurement gate (added after the other blocks so no block's noise stream changes).
  const MeasuredPositions measured_positions =
      AddMeasuredPositions(builder, noise.output("corrupted"), kJoints, config.faults, config.gate, dt);
  const OutputPort measured = measured_positions.q;
  gate_ = measured_positions.gate;

  builder.Connect(plant.output("q"), noise.input("signal"));
  builder.Connect(measured, estimator.input("q"));
  builder.Connect(trajectory.output("q_ref"), policy.input("q_ref"));
  builder.Connect(trajectory.output("qdot_ref"), policy.input("qdot_ref"));
  builder.Connect(trajectory.output("qdd_ref"), policy.input("qdd_ref"));
  builder.Connect(measured, policy.input("q"));
  builder.Connect(estimator.output("qdot"), policy.input("qdot"));
  builder.Connect(measured, feedforward.input("q"));
  builder.Connect(estimator.output("qdot"), feedforward.input("qdot"));
  builder.Connect(policy.output("qdd_desired"), feedforward.input("qdd_desired"));
  builder.Connect(feedforward.output("tau_rbd"), torque.input("u0"));
  int term = 1;
  const bool scheduled = use_offset && config.learning_rate_schedule.enabled;
  if (use_offset) {
    auto& offset = builder.Add<OffsetAdapter>("offset", kJoints, config.learning_rate, config.offset_smoothing, dt,
                                              /*reads_sample_trusted=*/false, /*reads_learning_rate=*/scheduled);
    builder.Connect(policy.output("qdd_desired"), offset.input("qdd_desired"));
    builder.Connect(estimator.output("qdd_actual"), offset.input("qdd_actual"));
    builder.Connect(offset.output("w"), torque.input("u" + std::to_string(term++)));
    offset_ = &offset;
  }
  if (use_gp) {
    GaussianProcessErrorModel::Params gp_params = config.gp;
    gp_params.reads_sample_trusted = gate_ != nullptr;  // behind the gate, learn only from vouched samples
    gp_params.computes_predictive_variance = scheduled;
    auto& gp = builder.Add<GaussianProcessErrorModel>("gp", model, gp_params, dt);
    if (gate_) builder.Connect(gate_->output("sample_trusted"), gp.input("sample_trusted"));
    builder.Connect(measured, gp.input("q"));
    builder.Connect(estimator.output("qdot"), gp.input("qdot"));
    builder.Connect(policy.output("qdd_desired"), gp.input("qdd_desired"));
    builder.Connect(estimator.output("qdd_actual"), gp.input("qdd_actual"));
    builder.Connect(torque.output("sum"), gp.input("tau"));
    builder.Connect(gp.output("psi"), torque.input("u" + std::to_string(term++)));
    gp_ = &gp;
  }
  if (scheduled) {
    // Added last, so that no block's noise stream changes: the runs compare with the fixed rates seed by seed.
    AddLearningRateSchedule(builder, kJoints, config.learning_rate_schedule.params, dt, policy.output("qdd_desired"),
                            estimator.output("qdd_actual"), use_gp ? gp_ : nullptr, *offset_);
  }
  builder.Connect(torque.output("sum"), plant.input("tau"));

  trajectory_ = &trajectory;
  plant_ = &plant;
  estimator_ = &estimator;
  torque_ = torque.output("sum");
  desired_acceleration_ = policy.output("qdd_desired");
  actual_acceleration_ = estimator.output("qdd_actual");
  diagram_ = std::make_unique<Diagram>(builder.Build());
}

void PlanarScenario::SetInitialConditions(Context& context) const {
  Eigen::VectorXd q(kJoints), qdot(kJoints), qdd(kJoints);
  trajectory_->Evaluate(0.0, q, qdot, qdd);
  plant_->SetState(context, q, qdot);
  estimator_->SetInitialMotion(context, q, qdot, qdd);
  if (gate_) gate_->SetInitialMotion(context, q, qdot, qdd);
  context.SetRandomSeed(static_cast<std::uint64_t>(config_.seed));
}

PlanarRunResult PlanarScenario::Run(std::ostream* csv_log) const {
  const auto start = std::chrono::steady_clock::now();
  SimulatorOptions options;
  options.integrator = config_.integrator;
  const auto ticks = static_cast<std::int64_t>(std::llround(config_.duration_sec / config_.control_period_sec));
  LoggedSimulation simulation(*diagram_, options, ticks, csv_log);
  SetInitialConditions(simulation.context());
  // Rows 0..ticks: every control tick, and the state the last command led to.
  simulation.Log(trajectory_->output("q_ref"), "q_ref");
  simulation.Log(plant_->output("q"), "q");
  simulation.Log(plant_->output("qdot"), "qdot");
  simulation.Log(desired_acceleration_, "qdd_desired");
  simulation.Log(actual_acceleration_, "qdd_actual");
  simulation.Log(torque_, "tau");
  if (offset_) simulation.Log(offset_->output("w"), "w");
  if (gp_) simulation.Log(gp_->output("psi"), "psi");

  // The metrics, accumulated tick by tick over the control ticks 0..ticks-1 (the final evaluation is the
  // state after them).
  const OutputPort q_ref = trajectory_->output("q_ref");
  const OutputPort q = plant_->output("q");
  const OutputPort w = offset_ ? offset_->output("w") : OutputPort{};
  const OutputPort gp_psi = gp_ ? gp_->output("psi") : OutputPort{};
  WatchForDivergence(simulation, config_.divergence, q, plant_->output("qdot"), torque_, w, gp_psi);
  RunningAbsStatistics position_error(kJoints), acceleration_error(kJoints), offset(kJoints), psi(kJoints);
  MeansByTenth position_error_by_tenth(ticks);
  Eigen::VectorXd previous_desired = Eigen::VectorXd::Zero(kJoints);
  RejectedSampleTicks rejected_samples(offset_, gp_);
  simulation.AddMonitor([&](const Context& context) {
    rejected_samples.Update(context);
    const std::int64_t k = context.tick();
    if (k >= ticks) return;
    const ConstVectorView reference = context.output(q_ref), position = context.output(q);
    position_error.AddDifference(reference, position);
    double error = 0.0;
    for (int j = 0; j < kJoints; ++j) error += std::abs(reference[j] - position[j]);
    position_error_by_tenth.Add(k, error, kJoints);
    // qdd_actual at tick k is the acceleration of tick k-1: pair it with the desired value of tick k-1.
    if (k > 0) acceleration_error.AddDifference(previous_desired, context.output(actual_acceleration_));
    previous_desired = context.output(desired_acceleration_);
    if (offset_) offset.Add(context.output(w));
    if (gp_) psi.Add(context.output(gp_psi));
  });
  const SimulationOutcome outcome = simulation.Run();
  const Simulator& simulator = simulation.simulator();

  PlanarRunResult result;
  result.config = config_;
  result.status = RunStatusOf(outcome);
  result.ticks = ticks;
  result.tracking_error_position = position_error.Mean();
  result.tracking_error_position_by_decile = position_error_by_tenth.Means();
  result.max_abs_position_error = position_error.Max();
  rejected_samples.Update(simulator.context());  // a run stopped at a tick is not monitored there
  result.rejected_samples = rejected_samples.ticks();
  if (acceleration_error.samples() > 0) result.tracking_error_acceleration = acceleration_error.Mean();
  if (offset_) {
    result.mean_abs_offset = offset.Mean();
  }
  if (gate_) {
    result.gate_replaced_samples = gate_->RejectedSamples(simulator.context());
    result.gate_relocks = gate_->Relocks(simulator.context());
  }
  if (gp_) {
    const Context& context = simulator.context();
    result.mean_abs_gp_feedforward = psi.Mean();
    result.jitter_recoveries = gp_->JitterRecoveries(context);
    result.untrusted_samples = gp_->UntrustedSamples(context);
    result.accepted_hyperparameter_updates = gp_->AcceptedUpdates(context);
    result.rejected_hyperparameter_updates = gp_->RejectedUpdates(context);
    result.gp_no_accepted_updates = result.accepted_hyperparameter_updates == 0;
    result.gp_inert = !(result.mean_abs_gp_feedforward >= kInertGpFeedforward);
  }
  result.integrator_steps = simulator.integrator_statistics().steps;

  result.tick_median_us = outcome.tick_us.median;
  result.tick_p99_us = outcome.tick_us.p99;
  result.tick_max_us = outcome.tick_us.max;
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace idlearn
