#pragma once
/// @file
/// What the KUKA experiments add to the arm that its rigid-body model does not know: friction of the true
/// arm, a torque bias and noise on the command, acceleration and encoder noise.

#include <cstdint>
#include <vector>

#include "blocks/noise_injector.h"
#include "plants/joint_friction.h"

namespace idlearn {

/// The disturbances of the simulated KUKA LWR 4+ (shared by the study and the baseline fit).
struct KukaDisturbances {
  double torque_bias_nm = 0.2;                    ///< per-joint constant bias drawn uniformly from [-b, b] [N m]
  double torque_noise_std_nm = 0.01;              ///< Gaussian torque noise [N m]
  double acceleration_noise_std = 0.05;           ///< a of the acceleration noise [rad/s^2]
  double acceleration_noise_relative_std = 0.05;  ///< b of the acceleration noise (std b |qdd|)
  double encoder_noise_std_rad = 0.0;             ///< Gaussian noise on measured positions [rad]
  bool friction_enabled = true;  ///< per-joint viscous + Coulomb + stiction friction (KUKA LWR 4+ values)
  double friction_scale = 1.0;   ///< multiplies every friction coefficient
};

/// The true arm's per-joint friction: KukaLwr4JointFriction() scaled by friction_scale, or none (empty)
/// when friction is off or its scale is 0.
std::vector<JointFriction::Params> KukaTrueArmFriction(const KukaDisturbances& disturbances);

/// The noise on the commanded torque: the per-joint bias KukaTorqueBiases(seed, torque_bias_nm) plus Gaussian
/// noise of std torque_noise_std_nm, on every joint of the arm.
NoiseInjector::Params KukaTorqueNoise(const KukaDisturbances& disturbances, std::int64_t seed);
/// Gaussian noise of std encoder_noise_std_rad on the measured positions.
NoiseInjector::Params KukaEncoderNoise(const KukaDisturbances& disturbances);
/// Noise on the measured accelerations, std acceleration_noise_std + acceleration_noise_relative_std |qdd|.
NoiseInjector::Params KukaAccelerationNoise(const KukaDisturbances& disturbances);

}  // namespace idlearn
