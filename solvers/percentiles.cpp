#include "solvers/percentiles.h"

#include <algorithm>
#include <cstddef>

namespace idlearn {

double PercentileOfSorted(const std::vector<double>& sorted, double p) {
  const std::size_t n = sorted.size();
  return sorted[std::min(n - 1, static_cast<std::size_t>(p * static_cast<double>(n)))];
}

SampleSummary SummarizeSamples(std::vector<double>& samples) {
  SampleSummary summary;
  if (samples.empty()) return summary;
  std::sort(samples.begin(), samples.end());
  summary.median = PercentileOfSorted(samples, 0.5);
  summary.p95 = PercentileOfSorted(samples, 0.95);
  summary.p99 = PercentileOfSorted(samples, 0.99);
  summary.p999 = PercentileOfSorted(samples, 0.999);
  summary.max = samples.back();
  return summary;
}

}  // namespace idlearn
