#pragma once
/// @file
/// Hyperparameters of the squared-exponential Gaussian process that learns one joint's torque error.

namespace idlearn {

/// theta = {sigma_y, sigma_f, lambda} of the squared-exponential GP (Meier et al. 2016, Sec. III-A):
/// k(x, x') = signal_std^2 exp(-|x - x'|^2 / (2 length_scale^2)), observation noise variance noise_std^2.
/// All three are standard deviations / lengths (not variances) and must be finite and > 0.
struct GpHyperparameters {
  double noise_std;     ///< sigma_y, in units of the target (N m for a joint torque), > 0.
  double signal_std;    ///< sigma_f, in units of the target, > 0.
  double length_scale;  ///< lambda, in units of the (possibly mixed-unit) input vector, > 0.
};

}  // namespace idlearn
