#pragma once
/// @file
/// The per-joint torque biases of the KUKA scenarios, drawn from their seed.

#include <Eigen/Core>
#include <cstdint>

namespace idlearn {

/// kKukaJoints biases drawn uniformly from [-b, b] [N m] by a SplitMix64 stream of `seed` (portable, so every
/// platform draws the same biases).
Eigen::VectorXd KukaTorqueBiases(std::int64_t seed, double b);

}  // namespace idlearn
