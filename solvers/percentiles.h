#pragma once
/// @file
/// Nearest-rank percentiles of measured samples (tick durations, run times).

#include <vector>

namespace idlearn {

/// Median, 95th, 99th and 99.9th percentiles and maximum of a set of samples, in the samples' unit
/// (all 0 for no samples).
struct SampleSummary {
  double median = 0.0, p95 = 0.0, p99 = 0.0, p999 = 0.0, max = 0.0;
};

/// The sample of rank floor(p * n) (clamped to the last) of `sorted` (ascending, non-empty), p in [0, 1].
double PercentileOfSorted(const std::vector<double>& sorted, double p);
/// Sorts `samples` in place and summarises them.
SampleSummary SummarizeSamples(std::vector<double>& samples);

}  // namespace idlearn
