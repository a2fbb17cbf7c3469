#pragma once
/// @file
/// The mean of a quantity over each tenth of a run of known length, accumulated one sample at a time.

#include <array>
#include <cstdint>

namespace idlearn {

/// Sums and counts for the ten tenths of a run of `samples` samples: sample k (0-based) belongs to tenth
/// floor(10 k / samples), so the tenths hold samples 0..n/10-1, n/10..2n/10-1, ... (sizes differ by at
/// most one). Fixed memory; Add() allocates nothing.
class MeansByTenth {
 public:
  static constexpr int kTenths = 10;

  /// A run of `samples` >= 1 samples (throws std::invalid_argument otherwise).
  explicit MeansByTenth(std::int64_t samples);

  /// Adds, for sample `index` in [0, samples), `sum`, the sum of `values` numbers (e.g. the errors of
  /// all joints at one tick); indices outside the run are ignored.
  void Add(std::int64_t index, double sum, int values);
  /// Mean of the numbers added to each tenth (sum / count); NaN for a tenth without any (a run of fewer
  /// than 10 samples, or one that stopped early).
  std::array<double, kTenths> Means() const;

 private:
  std::int64_t samples_;
  std::array<double, kTenths> sums_{};
  std::array<std::int64_t, kTenths> counts_{};
};

}  // namespace idlearn
