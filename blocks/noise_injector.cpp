#include "blocks/noise_injector.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "solvers/counter_based_normal.h"

namespace idlearn {

NoiseInjector::Params NoiseInjector::GaussianNoise(int size, double std_dev) {
  return Params{Eigen::VectorXd::Zero(size), Eigen::VectorXd::Constant(size, std_dev), Eigen::VectorXd::Zero(size)};
}

NoiseInjector::NoiseInjector(const Params& params) : params_(params) {
  const auto n = params_.std.size();
  if (n < 1 || params_.bias.size() != n || params_.relative_std.size() != n) {
    throw std::invalid_argument("NoiseInjector: bias, std and relative_std must have the signal's size (>= 1)");
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    if (!(params_.std[i] >= 0.0) || !std::isfinite(params_.std[i]) || !(params_.relative_std[i] >= 0.0) ||
        !std::isfinite(params_.relative_std[i]) || !std::isfinite(params_.bias[i])) {
      throw std::invalid_argument("NoiseInjector: component " + std::to_string(i) +
                                  ": std and relative_std must be finite and >= 0, bias finite");
    }
  }
  signal_ = DeclareInputPort("signal", static_cast<int>(n));
  DeclareOutputPort("corrupted", static_cast<int>(n), &NoiseInjector::CalcCorrupted);
}

void NoiseInjector::CalcCorrupted(const BlockContext& context, VectorView out) const {
  const auto u = context.input(signal_);
  const std::uint64_t seed = context.random_seed();
  const auto tick = static_cast<std::uint64_t>(context.tick());
  for (Eigen::Index i = 0; i < u.size(); ++i) {
    const double std_dev = params_.std[i] + params_.relative_std[i] * std::abs(u[i]);
    double value = u[i] + params_.bias[i];
    if (std_dev > 0.0) value += std_dev * CounterBasedNormal(seed, tick, 2 * i);
    out[i] = value;
  }
}

}  // namespace idlearn
