#include "solvers/means_by_tenth.h"

#include <limits>
#include <stdexcept>
#include <string>

namespace idlearn {

MeansByTenth::MeansByTenth(std::int64_t samples) : samples_(samples) {
  if (samples < 1) throw std::invalid_argument("MeansByTenth: samples must be >= 1, got " + std::to_string(samples));
}

void MeansByTenth::Add(std::int64_t index, double sum, int values) {
  if (index < 0 || index >= samples_) return;
  // 10 k / n without overflow for any k < n <= 2^63 / 10; runs are far shorter (at most 1e8 ticks).
  const auto tenth = static_cast<std::size_t>((index * kTenths) / samples_);
  sums_[tenth] += sum;
  counts_[tenth] += values;
}

std::array<double, MeansByTenth::kTenths> MeansByTenth::Means() const {
  std::array<double, kTenths> means{};
  for (std::size_t t = 0; t < means.size(); ++t) {
    means[t] = counts_[t] > 0 ? sums_[t] / static_cast<double>(counts_[t]) : std::numeric_limits<double>::quiet_NaN();
  }
  return means;
}

}  // namespace idlearn
