#include "diagrams/kuka/kuka_disturbances.h"

#include "diagrams/kuka/kuka_policies.h"
#include "diagrams/kuka/kuka_torque_biases.h"
#include "plants/kuka_lwr4_model.h"

namespace idlearn {

std::vector<JointFriction::Params> KukaTrueArmFriction(const KukaDisturbances& disturbances) {
  if (!disturbances.friction_enabled || !(disturbances.friction_scale > 0.0)) return {};
  std::vector<JointFriction::Params> friction = KukaLwr4JointFriction();
  for (JointFriction::Params& f : friction) {
    f.viscous *= disturbances.friction_scale;
    f.coulomb *= disturbances.friction_scale;
    f.static_friction *= disturbances.friction_scale;
  }
  return friction;
}

NoiseInjector::Params KukaTorqueNoise(const KukaDisturbances& disturbances, std::int64_t seed) {
  NoiseInjector::Params params = NoiseInjector::GaussianNoise(kKukaJoints, disturbances.torque_noise_std_nm);
  params.bias = KukaTorqueBiases(seed, disturbances.torque_bias_nm);
  return params;
}

NoiseInjector::Params KukaEncoderNoise(const KukaDisturbances& disturbances) {
  return NoiseInjector::GaussianNoise(kKukaJoints, disturbances.encoder_noise_std_rad);
}

NoiseInjector::Params KukaAccelerationNoise(const KukaDisturbances& disturbances) {
  NoiseInjector::Params params = NoiseInjector::GaussianNoise(kKukaJoints, disturbances.acceleration_noise_std);
  params.relative_std = Eigen::VectorXd::Constant(kKukaJoints, disturbances.acceleration_noise_relative_std);
  return params;
}

}  // namespace idlearn
