#include "diagrams/kuka/kuka_scenario.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "blocks/adder.h"
#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/logged_simulation.h"
#include "blocks/noise_injector.h"
#include "blocks/rbd_feedforward.h"
#include "diagrams/kuka/kuka_policies.h"
#include "plants/chain_inverse_dynamics_model.h"
#include "plants/kuka_lwr4_model.h"
#include "plants/provided_robots.h"
#include "solvers/percentiles.h"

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
  auto model = std::make_shared<ChainInverseDynamicsModel>(ModelChain(config, chain));

  KukaPolicySettings settings;
  settings.period_sec = dt;
  DiagramBuilder builder;
  auto& sequencer = builder.Add<LqrPolicySequencer>("policy", KukaPolicySequencerParams(config.policy, settings));
  auto& plant = builder.Add<ChainPlant>("arm", chain, TrueArm(config));
  auto& encoder_noise = builder.Add<NoiseInjector>("encoder_noise", KukaEncoderNoise(config.disturbances));
  auto& estimator = builder.Add<FiniteDifferenceEstimator>("finite_difference", n, dt);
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

  builder.Connect(plant.output("q"), encoder_noise.input("signal"));
  builder.Connect(encoder_noise.output("corrupted"), estimator.input("q"));
  builder.Connect(estimator.output("qdd_actual"), acceleration_noise.input("signal"));
  builder.Connect(plant.output("q"), true_estimator.input("q"));
  builder.Connect(plant.output("q"), limits.input("q"));
  builder.Connect(encoder_noise.output("corrupted"), sequencer.input("q"));
  builder.Connect(estimator.output("qdot"), sequencer.input("qdot"));
  builder.Connect(encoder_noise.output("corrupted"), feedforward.input("q"));
  builder.Connect(estimator.output("qdot"), feedforward.input("qdot"));
  builder.Connect(sequencer.output("qdd_desired"), feedforward.input("qdd_desired"));
  builder.Connect(feedforward.output("tau_rbd"), torque.input("u0"));
  int term = 1;
  if (use_offset) {
    OffsetAdapter* offset = nullptr;
    if (config.offset_step == OffsetStep::kInertiaWeighted) {
      offset = &builder.Add<OffsetAdapter>("offset", model, config.learning_rate, config.offset_smoothing, dt);
      builder.Connect(encoder_noise.output("corrupted"), offset->input("q"));
    } else {
      offset = &builder.Add<OffsetAdapter>("offset", n, config.learning_rate, config.offset_smoothing, dt);
    }
    builder.Connect(sequencer.output("qdd_desired"), offset->input("qdd_desired"));
    builder.Connect(acceleration_noise.output("corrupted"), offset->input("qdd_actual"));
    builder.Connect(offset->output("w"), torque.input("u" + std::to_string(term++)));
    offset_ = offset;
  }
  if (use_gp) {
    auto& gp = builder.Add<GaussianProcessErrorModel>("gp", model, config.gp, dt);
    builder.Connect(encoder_noise.output("corrupted"), gp.input("q"));
    builder.Connect(estimator.output("qdot"), gp.input("qdot"));
    builder.Connect(sequencer.output("qdd_desired"), gp.input("qdd_desired"));
    builder.Connect(acceleration_noise.output("corrupted"), gp.input("qdd_actual"));
    builder.Connect(torque.output("sum"), gp.input("tau"));
    builder.Connect(gp.output("psi"), torque.input("u" + std::to_string(term++)));
    gp_ = &gp;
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
  true_estimator_->SetInitialMotion(context, home, zero, zero);
  context.SetRandomSeed(static_cast<std::uint64_t>(config_.seed));
}

KukaRunResult KukaScenario::Run() const {
  const auto start = std::chrono::steady_clock::now();
  SimulatorOptions options;
  options.integrator = config_.integrator;
  LoggedSimulation simulation(
      *diagram_, options, static_cast<std::int64_t>(std::llround(config_.duration_sec / config_.control_period_sec)));
  SetInitialConditions(simulation.context());
  simulation.Log(plant_->output("q"), "q");
  simulation.Log(plant_->output("qdot"), "qdot");
  simulation.Log(goal_, "goal");
  simulation.Log(desired_acceleration_, "qdd_desired");
  simulation.Log(measured_acceleration_, "qdd_measured");
  simulation.Log(true_acceleration_, "qdd_true");
  simulation.Log(torque_, "tau");
  if (offset_) simulation.Log(offset_->output("w"), "w");
  if (gp_) simulation.Log(gp_->output("psi"), "psi");
  const SampleSummary tick = simulation.Run();
  const SignalLogger& log = simulation.log();
  const std::int64_t ticks = simulation.ticks();

  KukaRunResult result;
  result.config = config_;
  result.ticks = ticks;
  // qdd at tick k+1 is the acceleration of tick k: pair it with the desired value of tick k (ticks 0..K-1).
  const auto desired = log.Signal("qdd_desired").topRows(ticks);
  const Eigen::MatrixXd acceleration_error = (desired - log.Signal("qdd_true").middleRows(1, ticks)).cwiseAbs();
  result.tracking_error_acceleration = acceleration_error.mean();
  result.tracking_error_acceleration_per_joint = acceleration_error.colwise().mean().transpose();
  result.tracking_error_acceleration_measured =
      (desired - log.Signal("qdd_measured").middleRows(1, ticks)).cwiseAbs().mean();
  result.tracking_error_position =
      (log.Signal("q").topRows(ticks) - log.Signal("goal").topRows(ticks)).cwiseAbs().mean();
  result.max_abs_torque = log.Signal("tau").topRows(ticks).cwiseAbs().maxCoeff();
  const Context& context = simulation.simulator().context();
  if (offset_) {
    result.mean_abs_offset = log.Signal("w").topRows(ticks).cwiseAbs().mean();
    result.mean_abs_offset_per_joint = log.Signal("w").topRows(ticks).cwiseAbs().colwise().mean().transpose();
    result.rejected_samples += offset_->RejectedSamples(context);
  }
  if (gp_) {
    result.mean_abs_gp_feedforward = log.Signal("psi").topRows(ticks).cwiseAbs().mean();
    result.mean_abs_gp_feedforward_per_joint = log.Signal("psi").topRows(ticks).cwiseAbs().colwise().mean().transpose();
    result.rejected_samples += gp_->RejectedSamples(context);
    result.accepted_hyperparameter_updates = gp_->AcceptedUpdates(context);
    result.rejected_hyperparameter_updates = gp_->RejectedUpdates(context);
  }
  if (config_.log_csv) result.csv_log = log.ToCsv();
  result.policy_switches = sequencer_->Switches(context);
  result.timeouts = sequencer_->Timeouts(context);
  result.joint_limit_violations = limits_->ViolationTicks(context);
  result.tick_median_us = tick.median;
  result.tick_p99_us = tick.p99;
  result.tick_max_us = tick.max;
  result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.real_time_factor = config_.duration_sec / result.wall_seconds;
  return result;
}

}  // namespace idlearn
