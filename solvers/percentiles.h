#pragma once
/// @file
/// Nearest-rank percentiles of measured samples (tick durations, run times).

#include <vector>

namespace idlearn {

/// Median, tail percentiles and maximum of a set of samples (all 0 for no samples).
struct SampleSummary {
  double median = 0.0;
  double p95 = 0.0;
  double p99 = 0.0;
  double p999 = 0.0;
  double max = 0.0;
};

/// The sample of rank floor(p * n) (clamped to the last) of `sorted` (ascending, non-empty), p in [0, 1].
double PercentileOfSorted(const std::vector<double>& sorted, double p);
/// Sorts `samples` in place and summarises them.
SampleSummary SummarizeSamples(std::vector<double>& samples);

}  // namespace idlearn
