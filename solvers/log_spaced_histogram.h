#pragma once
/// @file
/// Percentiles of positive samples (e.g. tick durations) in bounded memory: a fixed log-spaced histogram.

#include <array>
#include <cstdint>

#include "solvers/percentiles.h"

namespace idlearn {

/// Counts samples in kBins fixed bins spaced evenly in log10 from kLowest to kHighest (kBinsPerDecade
/// per decade), so that any number of samples takes the same memory (about 19 KB) and Add() allocates
/// nothing. A percentile is the nearest-rank sample of PercentileOfSorted() located to its bin and reported
/// as the bin's geometric centre, clamped to the smallest and largest sample: within a relative error of
/// kRelativeResolution (0.58%) of the exact nearest-rank value. The minimum and maximum are exact. Samples
/// below kLowest (and non-finite or non-positive ones) count in the first bin, samples above kHighest in
/// the last.
class LogSpacedHistogram {
 public:
  static constexpr double kLowest = 1e-3;  ///< lower edge of the first bin
  static constexpr int kDecades = 12;      ///< kLowest .. kHighest = 1e9
  static constexpr int kBinsPerDecade = 200;
  static constexpr int kBins = kDecades * kBinsPerDecade;
  /// Largest relative error of a reported percentile inside [kLowest, kHighest]: 10^(1/(2 kBinsPerDecade)) - 1.
  static constexpr double kRelativeResolution = 0.0058;

  /// Counts `sample`.
  void Add(double sample);
  /// Number of samples added.
  std::int64_t count() const { return count_; }
  /// The nearest-rank percentile p in [0, 1] (see the class comment); 0 without samples.
  double Percentile(double p) const;
  /// Median, p95, p99, p99.9 (each as Percentile()) and the exact maximum; all 0 without samples.
  SampleSummary Summary() const;

 private:
  std::array<std::int64_t, kBins> counts_{};
  std::int64_t count_ = 0;
  double min_ = 0.0;
  double max_ = 0.0;
};

}  // namespace idlearn
