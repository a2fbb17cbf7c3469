#include "solvers/log_spaced_histogram.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "solvers/percentiles.h"

namespace idlearn {
namespace {

TEST(LogSpacedHistogramTest, PercentilesAreTheExactNearestRankValuesToWithinTheResolution) {
  std::mt19937_64 random(7);
  std::lognormal_distribution<double> durations(std::log(20.0), 0.8);  // tick-like durations [us]
  LogSpacedHistogram histogram;
  std::vector<double> samples;
  for (int i = 0; i < 100000; ++i) {
    const double sample = durations(random);
    histogram.Add(sample);
    samples.push_back(sample);
  }
  const SampleSummary exact = SummarizeSamples(samples);
  const SampleSummary binned = histogram.Summary();
  EXPECT_EQ(histogram.count(), 100000);
  const double resolution = LogSpacedHistogram::kRelativeResolution;
  EXPECT_NEAR(binned.median, exact.median, resolution * exact.median);
  EXPECT_NEAR(binned.p95, exact.p95, resolution * exact.p95);
  EXPECT_NEAR(binned.p99, exact.p99, resolution * exact.p99);
  EXPECT_NEAR(binned.p999, exact.p999, resolution * exact.p999);
  EXPECT_EQ(binned.max, exact.max);  // exact
  // The documented resolution is the half-width of a bin in log space.
  EXPECT_NEAR(resolution, std::pow(10.0, 0.5 / LogSpacedHistogram::kBinsPerDecade) - 1.0, 1e-4);
}

TEST(LogSpacedHistogramTest, FewSamplesAndOutOfRangeSamplesStayWithinTheSamples) {
  LogSpacedHistogram histogram;
  EXPECT_EQ(histogram.Summary().median, 0.0);  // no samples
  histogram.Add(12.5);
  EXPECT_EQ(histogram.Percentile(0.5), 12.5);  // one sample: itself
  EXPECT_EQ(histogram.Summary().max, 12.5);
  histogram.Add(1e-6);  // below the first bin
  histogram.Add(1e12);  // above the last
  EXPECT_EQ(histogram.Percentile(0.0), 1e-6);
  EXPECT_EQ(histogram.Percentile(1.0), 1e12);
  EXPECT_NEAR(histogram.Percentile(0.5), 12.5, LogSpacedHistogram::kRelativeResolution * 12.5);
}

}  // namespace
}  // namespace idlearn
