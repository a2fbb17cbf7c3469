#pragma once
/// @file
/// Seeded sensor/actuator corruption: bias plus zero-mean Gaussian noise, absolute and relative.

#include <Eigen/Core>

#include "blocks/framework/block.h"

namespace idlearn {

/// Adds to its input, per component i and tick k:
///   y_i = u_i + bias_i + (std_i + relative_std_i * |u_i|) * n,   n ~ N(0, 1),
/// i.e. zero-mean Gaussian noise whose standard deviation is a + b |u| (a = std_i, b = relative_std_i).
/// The absolute part models position noise (the planar study) or torque noise; the bias a torque bias;
/// the relative part noise that grows with the signal's magnitude (acceleration noise of the KUKA study).
/// Samples are a function of (Context seed, block, tick, component) only: reproducible, stateless and
/// identical however often a tick is evaluated. Units are those of the signal.
class NoiseInjector final : public Block {
 public:
  /// Corruption of each component (all vectors of the signal's size, std >= 0).
  struct Params {
    Eigen::VectorXd bias;
    Eigen::VectorXd std;
    Eigen::VectorXd relative_std;
  };
  /// Zero-mean noise of standard deviation `std_dev` (>= 0) on every component, no bias.
  static Params GaussianNoise(int size, double std_dev);

  /// Throws std::invalid_argument for a negative or non-finite deviation or a size mismatch.
  explicit NoiseInjector(const Params& params);

 private:
  void CalcCorrupted(const BlockContext& context, VectorView out) const;
  Params params_;
  InputPort signal_;
};

}  // namespace idlearn
