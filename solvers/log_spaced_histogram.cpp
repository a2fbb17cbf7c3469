#include "solvers/log_spaced_histogram.h"

#include <algorithm>
#include <cmath>

namespace idlearn {
namespace {

int BinOf(double sample) {
  if (!(sample > LogSpacedHistogram::kLowest)) return 0;  // also NaN and non-positive samples
  const double position = std::log10(sample / LogSpacedHistogram::kLowest) * LogSpacedHistogram::kBinsPerDecade;
  if (!(position < LogSpacedHistogram::kBins)) return LogSpacedHistogram::kBins - 1;
  return static_cast<int>(position);
}

/// The geometric centre of bin `bin`.
double CentreOf(int bin) {
  return LogSpacedHistogram::kLowest *
         std::pow(10.0, (static_cast<double>(bin) + 0.5) / LogSpacedHistogram::kBinsPerDecade);
}

}  // namespace

void LogSpacedHistogram::Add(double sample) {
  ++counts_[static_cast<std::size_t>(BinOf(sample))];
  if (count_ == 0) {
    min_ = max_ = sample;
  } else {
    min_ = std::min(min_, sample);
    max_ = std::max(max_, sample);
  }
  ++count_;
}

double LogSpacedHistogram::Percentile(double p) const {
  if (count_ == 0) return 0.0;
  // The rank PercentileOfSorted() takes: floor(p n), clamped to the last sample.
  const auto rank = std::min(count_ - 1, static_cast<std::int64_t>(p * static_cast<double>(count_)));
  if (rank == 0) return min_;
  if (rank == count_ - 1) return max_;
  std::int64_t below = 0;
  for (int bin = 0; bin < kBins; ++bin) {
    below += counts_[static_cast<std::size_t>(bin)];
    if (below > rank) return std::clamp(CentreOf(bin), min_, max_);
  }
  return max_;
}

SampleSummary LogSpacedHistogram::Summary() const {
  SampleSummary summary;
  if (count_ == 0) return summary;
  summary.median = Percentile(0.5);
  summary.p95 = Percentile(0.95);
  summary.p99 = Percentile(0.99);
  summary.p999 = Percentile(0.999);
  summary.max = max_;
  return summary;
}

}  // namespace idlearn
