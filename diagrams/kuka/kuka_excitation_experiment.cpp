#include "diagrams/kuka/kuka_excitation_experiment.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <vector>

#include "blocks/framework/diagram_builder.h"
#include "blocks/framework/signal_logger.h"
#include "blocks/framework/simulator.h"
#include "blocks/noise_injector.h"
#include "blocks/rbd_feedforward.h"
#include "blocks/tracking_policy.h"
#include "diagrams/kuka/kuka_policies.h"
#include "plants/chain_inverse_dynamics_model.h"
#include "plants/kuka_lwr4_model.h"

namespace idlearn {
namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;

ChainPlant::Params TrueArm(const KukaFitConfig& config) {
  ChainPlant::Params params;
  params.friction = KukaTrueArmFriction(config.disturbances);
  return params;
}

}  // namespace

SinusoidalTrajectory KukaExcitationExperiment::ExcitationTrajectory(const KukaFitConfig& config) {
  if (config.harmonics < 1) throw std::invalid_argument("KukaExcitationExperiment: harmonics must be >= 1");
  const RigidBodyChain chain = KukaLwr4Chain();
  const Eigen::VectorXd home = KukaHomePosture();
  double harmonic_sum = 0.0;
  for (int h = 1; h <= config.harmonics; ++h) harmonic_sum += 1.0 / h;
  std::vector<SinusoidalTrajectory::Term> terms;
  for (int i = 0; i < chain.num_joints(); ++i) {
    const ChainJoint& joint = chain.joints[i];
    const double room = std::min(joint.position_upper - home[i], home[i] - joint.position_lower);
    const double amplitude = std::clamp(room - config.limit_margin_rad, 0.0, config.amplitude_rad);
    for (int h = 1; h <= config.harmonics; ++h) {
      const double golden = 0.6180339887498949 * (7 * h + i);
      terms.push_back({i, amplitude / (h * harmonic_sum), config.base_frequency_hz * h * (1.0 + 0.13 * i),
                       kTwoPi * (golden - std::floor(golden))});
    }
  }
  return SinusoidalTrajectory(home, terms);
}

KukaExcitationExperiment::KukaExcitationExperiment(const KukaFitConfig& config) : config_(config) {
  const double dt = config.control_period_sec;
  const int n = kKukaJoints;
  const RigidBodyChain chain = KukaLwr4Chain();
  DiagramBuilder builder;
  auto& trajectory = builder.Add<SinusoidalTrajectory>("excitation", ExcitationTrajectory(config));
  auto& tracking = builder.Add<TrackingPolicy>("tracking", n, config.kp, config.kd);
  auto& feedforward =
      builder.Add<RbdFeedforward>("rbd_feedforward", std::make_shared<ChainInverseDynamicsModel>(chain));
  auto& torque_noise = builder.Add<NoiseInjector>("torque_noise", KukaTorqueNoise(config.disturbances, config.seed));
  auto& plant = builder.Add<ChainPlant>("arm", chain, TrueArm(config));
  auto& encoder_noise = builder.Add<NoiseInjector>("encoder_noise", KukaEncoderNoise(config.disturbances));
  auto& estimator = builder.Add<FiniteDifferenceEstimator>("finite_difference", n, dt);
  auto& acceleration_noise =
      builder.Add<NoiseInjector>("acceleration_noise", KukaAccelerationNoise(config.disturbances));

  builder.Connect(trajectory.output("q_ref"), tracking.input("q_ref"));
  builder.Connect(trajectory.output("qdot_ref"), tracking.input("qdot_ref"));
  builder.Connect(trajectory.output("qdd_ref"), tracking.input("qdd_ref"));
  builder.Connect(plant.output("q"), encoder_noise.input("signal"));
  builder.Connect(encoder_noise.output("corrupted"), estimator.input("q"));
  builder.Connect(estimator.output("qdd_actual"), acceleration_noise.input("signal"));
  builder.Connect(encoder_noise.output("corrupted"), tracking.input("q"));
  builder.Connect(estimator.output("qdot"), tracking.input("qdot"));
  builder.Connect(encoder_noise.output("corrupted"), feedforward.input("q"));
  builder.Connect(estimator.output("qdot"), feedforward.input("qdot"));
  builder.Connect(tracking.output("qdd_desired"), feedforward.input("qdd_desired"));
  builder.Connect(feedforward.output("tau_rbd"), torque_noise.input("signal"));
  builder.Connect(torque_noise.output("corrupted"), plant.input("tau"));

  plant_ = &plant;
  estimator_ = &estimator;
  trajectory_ = &trajectory;
  measured_q_ = encoder_noise.output("corrupted");
  measured_acceleration_ = acceleration_noise.output("corrupted");
  commanded_torque_ = feedforward.output("tau_rbd");
  diagram_ = std::make_unique<Diagram>(builder.Build());
}

InverseDynamicsSamples KukaExcitationExperiment::Run() const {
  const int n = kKukaJoints;
  const double dt = config_.control_period_sec;
  const auto ticks = static_cast<std::int64_t>(std::llround(config_.duration_sec / dt));
  if (ticks < 3 || ticks > 100000000) {
    throw std::invalid_argument("KukaExcitationExperiment: duration_sec / control_period_sec must be in [3, 1e8]");
  }
  SimulatorOptions options;
  options.tick_period_sec = dt;
  options.integrator = config_.integrator;
  Simulator simulator(*diagram_, options);
  Context& context = simulator.context();
  Eigen::VectorXd q0(n), qdot0(n), qdd0(n);
  trajectory_->Evaluate(0.0, q0, qdot0, qdd0);
  plant_->SetState(context, q0, qdot0);
  estimator_->SetInitialMotion(context, q0, qdot0, qdd0);
  context.SetRandomSeed(static_cast<std::uint64_t>(config_.seed));

  SignalLogger log(static_cast<int>(ticks) + 1);
  log.AddSignal(measured_q_, "q");
  log.AddSignal(measured_acceleration_, "qdd");
  log.AddSignal(commanded_torque_, "tau");
  simulator.AddMonitor([&log](const Context& c) { log.Record(c); });
  simulator.Initialize();
  for (std::int64_t k = 0; k < ticks; ++k) simulator.Step();

  const auto q = log.Signal("q");
  const auto qdd = log.Signal("qdd");
  const auto tau = log.Signal("tau");
  const int count = static_cast<int>(ticks) - 1;
  InverseDynamicsSamples samples;
  samples.q = q.middleRows(1, count).transpose();
  samples.qdot = (q.middleRows(2, count) - q.topRows(count)).transpose() / (2.0 * dt);
  samples.qdd = qdd.middleRows(2, count).transpose();
  samples.tau = 0.5 * (tau.topRows(count) + tau.middleRows(1, count)).transpose();
  return samples;
}

}  // namespace idlearn
