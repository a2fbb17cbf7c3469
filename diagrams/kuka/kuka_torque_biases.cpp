#include "diagrams/kuka/kuka_torque_biases.h"

#include "diagrams/kuka/kuka_policies.h"

namespace idlearn {

Eigen::VectorXd KukaTorqueBiases(std::int64_t seed, double b) {
  std::uint64_t state = static_cast<std::uint64_t>(seed) * 0x9E3779B97F4A7C15ULL + 0x5EED0B1A5ULL;
  Eigen::VectorXd bias(kKukaJoints);
  for (int i = 0; i < kKukaJoints; ++i) {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    z ^= z >> 31;
    const double unit = static_cast<double>(z >> 11) * 0x1.0p-53;  // [0, 1)
    bias[i] = b * (2.0 * unit - 1.0);
  }
  return bias;
}

}  // namespace idlearn
