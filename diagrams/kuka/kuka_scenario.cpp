#include "diagrams/kuka/kuka_scenario.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/adder.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/logged_simulation.h"
#include "blocks/noise_injector.h"
#include "blocks/rbd_feedforward.h"
#include "diagrams/divergence_watch.h"
#include "diagrams/kuka/kuka_policies.h"
#include "diagrams/learning_rate_schedule_wiring.h"
#include "diagrams/measured_positions.h"
#include "diagrams/motion_estimator_choice.h"
#include "diagrams/rejected_sample_ticks.h"
#include "diagrams/run_status.h"
#include "plants/kuka_lwr4_model.h"
#include "plants/provided_robots.h"
#include "solvers/means_by_tenth.h"
#include "solvers/running_abs_statistics.h"

namespace idlearn {
namespace {

/// The controller's rigid-body model: config.model_urdf, or the nominal KukaLwr4Chain() if it is empty.
RigidBodyChain ModelChain(const KukaConfig& config, const RigidBodyChain& nominal) {
  if (config.model_urdf.empty()) return nominal;
  try {
    RigidBodyChain model = LoadRobotChain(config.model_urdf);
    if (model.num_joints() != kKukaJoints) {
      throw std::invalid_argument("'" + config.model_urdf + "' has " + std::to_string(model.num_joints()) +
                                  " moving joints, the KUKA LWR 4+ has " + std::to_string(kKukaJoints));
    }
    return model;
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("KukaScenario: key 'model.urdf': ") + e.what());
  }
}

ChainPlant::Params TrueArm(const KukaConfig& config) {
  ChainPlant::Params params;
  params.friction = KukaTrueArmFriction(config.disturbances);
  if (config.payload_mass_kg > 0.0) {
    params.payload = ChainPlant::Payload{config.payload_mass_kg, config.payload_com_m, config.payload_attach_time_sec};
  }
  return params;
}

}  // namespace

KukaScenario::KukaScenario(const KukaConfig& config) : config_(config) {
  const double dt = config.control_period_sec;
  const int n = kKukaJoints;
  const RigidBodyChain chain = KukaLwr4Chain();  // the true arm
  const std::shared_ptr<const InverseDynamicsModel> model =
      MakeControllerModel(config.model_dynamics, ModelChain(config, chain));

  KukaPolicySettings settings;
  settings.period_sec = dt;
  DiagramBuilder builder;
  auto& sequencer = builder.Add<LqrPolicySequencer>("policy", KukaPolicySequencerParams(config.policy, settings));
  auto& plant = builder.Add<ChainPlant>("arm", chain, TrueArm(config));
  auto& encoder_noise = builder.Add<NoiseInjector>("encoder_noise", KukaEncoderNoise(config.disturbances));
  MotionEstimator& estimator = AddMotionEstimator(builder, n, dt, config.estimator);
  auto& acceleration_noise =
      builder.Add<NoiseInjector>("acceleration_noise", KukaAccelerationNoise(config.disturbances));
  auto& true_estimator = builder.Add<FiniteDifferenceEstimator>("true_finite_difference", n, dt);
  const Eigen::VectorXd upper = KukaJointUpperLimitsRad();
  auto& limits = builder.Add<JointLimitMonitor>("joint_limits", -upper, upper, dt);
  auto& feedforward = builder.Add<RbdFeedforward>("rbd_feedforward", model);
  const bool use_offset = config.variant != ControllerVariant::kNone;
  const bool use_gp = config.variant == ControllerVariant::kGpConst;
  auto& torque = builder.Add<Adder>("torque", 1 + (use_offset ? 1 : 0) + (use_gp ? 1 : 0), n);
  auto& torque_noise = builder.Add<NoiseInjector>("torque_noise", KukaTorqueNoise(config.disturbances, config.seed));
  // The measured positions the controller sees: the noisy encoder, optionally with injected sensor faults
  // and behind the measurement gate (added after the other blocks so no block's noise stream changes).
  const MeasuredPositions measured_positions =
      AddMeasuredPositions(builder, encoder_noise.output("corrupted"), n, config.faults, config.gate, dt);
  const OutputPort measured = measured_positions.q;
  gate_ = measured_positions.gate;

  builder.Connect(plant.output("q"), encoder_noise.input("signal"));
  builder.Connect(measured, estimator.input("q"));
  builder.Connect(estimator.output("qdd_actual"), acceleration_noise.input("signal"));
  builder.Connect(plant.output("q"), true_estimator.input("q"));
  builder.Connect(plant.output("q"), limits.input("q"));
  builder.Connect(measured, sequencer.input("q"));
  builder.Connect(estimator.output("qdot"), sequencer.input("qdot"));
  builder.Connect(measured, feedforward.input("q"));
  builder.Connect(estimator.output("qdot"), feedforward.input("qdot"));
  builder.Connect(sequencer.output("qdd_desired"), feedforward.input("qdd_desired"));
  builder.Connect(feedforward.output("tau_rbd"), torque.input("u0"));
  int term = 1;
  const bool scheduled = use_offset && config.learning_rate_schedule.enabled;
  if (use_offset) {
    OffsetAdapter* offset = nullptr;
    if (config.offset_step == OffsetStep::kInertiaWeighted) {
      offset = &builder.Add<OffsetAdapter>("offset", model, config.learning_rate, config.offset_smoothing, dt,
                                           /*reads_sample_trusted=*/false, /*reads_learning_rate=*/scheduled);
      builder.Connect(measured, offset->input("q"));
    } else {
      offset = &builder.Add<OffsetAdapter>("offset", n, config.learning_rate, config.offset_smoothing, dt,
                                           /*reads_sample_trusted=*/false, /*reads_learning_rate=*/scheduled);
    }
    builder.Connect(sequencer.output("qdd_desired"), offset->input("qdd_desired"));
    builder.Connect(acceleration_noise.output("corrupted"), offset->input("qdd_actual"));
    builder.Connect(offset->output("w"), torque.input("u" + std::to_string(term++)));
    offset_ = offset;
  }
  if (use_gp) {
    GaussianProcessErrorModel::Params gp_params = config.gp;
    gp_params.reads_sample_trusted = gate_ != nullptr;  // behind the gate, learn only from vouched samples
    gp_params.computes_predictive_variance = scheduled;
    auto& gp = builder.Add<GaussianProcessErrorModel>("gp", model, gp_params, dt);
    if (gate_) builder.Connect(gate_->output("sample_trusted"), gp.input("sample_trusted"));
    builder.Connect(measured, gp.input("q"));
    builder.Connect(estimator.output("qdot"), gp.input("qdot"));
    builder.Connect(sequencer.output("qdd_desired"), gp.input("qdd_desired"));
    builder.Connect(acceleration_noise.output("corrupted"), gp.input("qdd_actual"));
    builder.Connect(torque.output("sum"), gp.input("tau"));
    builder.Connect(gp.output("psi"), torque.input("u" + std::to_string(term++)));
    gp_ = &gp;
  }
  if (scheduled) {
    // Added last, so that no block's noise stream changes: the runs compare with the fixed rates seed by seed.
    AddLearningRateSchedule(builder, n, config.learning_rate_schedule.params, dt, sequencer.output("qdd_desired"),
                            acceleration_noise.output("corrupted"), use_gp ? gp_ : nullptr, *offset_);
  }
  builder.Connect(torque.output("sum"), torque_noise.input("signal"));
  builder.Connect(torque_noise.output("corrupted"), plant.input("tau"));

  plant_ = &plant;
  sequencer_ = &sequencer;
  estimator_ = &estimator;
  true_estimator_ = &true_estimator;
  limits_ = &limits;
  torque_ = torque.output("sum");
  desired_acceleration_ = sequencer.output("qdd_desired");
  measured_acceleration_ = acceleration_noise.output("corrupted");
  true_acceleration_ = true_estimator.output("qdd_actual");
  goal_ = sequencer.output("goal");
  diagram_ = std::make_unique<Diagram>(builder.Build());
}

void KukaScenario::SetInitialConditions(Context& context) const {
  const Eigen::VectorXd home = KukaHomePosture();
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(kKukaJoints);
  plant_->SetState(context, home, zero);
  estimator_->SetInitialMotion(context, home, zero, zero);
  if (gate_) gate_->SetInitialMotion(context, home, zero, zero);
  true_estimator_->SetInitialMotion(context, home, zero, zero);
  context.SetRandomSeed(static_cast<std::uint64_t>(config_.seed));
}

KukaRunResult KukaScenario::Run(std::ostream* csv_log) const {
  const auto start = std::chrono::steady_clock::now();
  SimulatorOptions options;
  options.integrator = config_.integrator;
  const auto ticks = static_cast<std::int64_t>(std::llround(config_.duration_sec / config_.control_period_sec));
  LoggedSimulation simulation(*diagram_, options, ticks, csv_log);
  SetInitialConditions(simulation.context());
  const OutputPort q = plant_->output("q");
  const OutputPort w = offset_ ? offset_->output("w") : OutputPort{};
  const OutputPort psi = gp_ ? gp_->output("psi") : OutputPort{};
  simulation.Log(q, "q");
  simulation.Log(plant_->output("qdot"), "qdot");
  simulation.Log(goal_, "goal");
  simulation.Log(desired_acceleration_, "qdd_desired");
  simulation.Log(measured_acceleration_, "qdd_measured");
  simulation.Log(true_acceleration_, "qdd_true");
  simulation.Log(torque_, "tau");
  if (offset_) simulation.Log(w, "w");
  if (gp_) simulation.Log(psi, "psi");
  WatchForDivergence(simulation, config_.divergence, q, plant_->output("qdot"), torque_, w, psi);

  // The metrics, accumulated tick by tick: over the control ticks 0..K-1, the accelerations of tick k from the
  // evaluation of tick k+1 (1..K).
  const int n = kKukaJoints;
  RunningAbsStatistics acceleration_error(n), measured_acceleration_error(n), position_error(n), torque(n), offset(n),
      feedforward(n);
  MeansByTenth position_error_by_tenth(ticks);
  Eigen::VectorXd previous_desired = Eigen::VectorXd::Zero(n);
  RejectedSampleTicks rejected_samples(offset_, gp_);
  simulation.AddMonitor([&](const Context& context) {
    rejected_samples.Update(context);
    const std::int64_t k = context.tick();
    // qdd at tick k+1 is the acceleration of tick k: pair it with the desired value of tick k.
    if (k > 0) {
      acceleration_error.AddDifference(previous_desired, context.output(true_acceleration_));
      measured_acceleration_error.AddDifference(previous_desired, context.output(measured_acceleration_));
    }
    if (k >= ticks) return;
    previous_desired = context.output(desired_acceleration_);
    const ConstVectorView position = context.output(q), goal = context.output(goal_);
    position_error.AddDifference(position, goal);
    double error = 0.0;
    for (int j = 0; j < n; ++j) error += std::abs(position[j] - goal[j]);
    position_error_by_tenth.Add(k, error, n);
    torque.Add(context.output(torque_));
    if (offset_) offset.Add(context.output(w));
    if (gp_) feedforward.Add(context.output(psi));
  });
  const SimulationOutcome outcome = simulation.Run();

  KukaRunResult result;
  result.config = config_;
  result.status = RunStatusOf(outcome);
  result.ticks = ticks;
  result.tracking_error_acceleration = acceleration_error.Mean();
  result.tracking_error_acceleration_per_joint = acceleration_error.MeanPerComponent();
  result.tracking_error_acceleration_measured = measured_acceleration_error.Mean();
  result.tracking_error_position = position_error.Mean();
  result.tracking_error_position_by_decile = position_error_by_tenth.Means();
  result.max_abs_torque = torque.Max();
  const Context& context = simulation.simulator().context();
  rejected_samples.Update(context);  // a run stopped at a tick is not monitored there
  result.rejected_samples = rejected_samples.ticks();
  if (gate_) {
    result.gate_replaced_samples = gate_->RejectedSamples(context);
    result.gate_relocks = gate_->Relocks(context);
  }
  if (offset_) {
    result.mean_abs_offset = offset.Mean();
    result.mean_abs_offset_per_joint = offset.MeanPerComponent();
  }
  if (gp_) {
    result.mean_abs_gp_feedforward = feedforward.Mean();
    result.mean_abs_gp_feedforward_per_joint = feedforward.MeanPerComponent();
    result.untrusted_samples = gp_->UntrustedSamples(context);
    result.accepted_hyperparameter_updates = gp_->AcceptedUpdates(context);
    result.rejected_hyperparameter_updates = gp_->RejectedUpdates(context);
    result.gp_no_accepted_updates = result.accepted_hyperparameter_updates == 0;
    result.gp_inert = !(result.mean_abs_gp_feedforward >= kInertGpFeedforward);
  }
  result.policy_switches = sequencer_->Switches(context);
  result.timeouts = sequencer_->Timeouts(context);
  result.joint_limit_violations = limits_->ViolationTicks(context);
  result.tick_median_us = outcome.tick_us.median;
  result.tick_p99_us = outcome.tick_us.p99;
  result.tick_max_us = outcome.tick_us.max;
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.real_time_factor = config_.duration_sec / result.wall_seconds;
  return result;
}

}  // namespace idlearn
