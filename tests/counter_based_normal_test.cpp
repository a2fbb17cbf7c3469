#include "solvers/counter_based_normal.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <unordered_set>
#include <vector>

namespace idlearn {
namespace {

constexpr int kSamples = 200000;
constexpr std::uint64_t kSeed = 12345;
constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;

/// Standard-normal CDF.
double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

/// kSamples values of one (seed, stream) over consecutive counters starting at `first_counter`.
std::vector<double> Samples(std::uint64_t seed, std::uint64_t stream, std::uint64_t first_counter = 0) {
  std::vector<double> x(kSamples);
  for (int k = 0; k < kSamples; ++k) x[k] = CounterBasedNormal(seed, first_counter + k, stream);
  return x;
}

struct Moments {
  double mean, variance, skewness, kurtosis;
};

Moments ComputeMoments(const std::vector<double>& x) {
  const double n = static_cast<double>(x.size());
  double mean = 0.0;
  for (double v : x) mean += v;
  mean /= n;
  double m2 = 0.0, m3 = 0.0, m4 = 0.0;
  for (double v : x) {
    const double d = v - mean;
    m2 += d * d;
    m3 += d * d * d;
    m4 += d * d * d * d;
  }
  m2 /= n;
  m3 /= n;
  m4 /= n;
  return {mean, m2, m3 / std::pow(m2, 1.5), m4 / (m2 * m2)};
}

double Correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const std::size_t n = std::min(a.size(), b.size());
  double ma = 0.0, mb = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    ma += a[i];
    mb += b[i];
  }
  ma /= n;
  mb /= n;
  double sab = 0.0, saa = 0.0, sbb = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sab += (a[i] - ma) * (b[i] - mb);
    saa += (a[i] - ma) * (a[i] - ma);
    sbb += (b[i] - mb) * (b[i] - mb);
  }
  return sab / std::sqrt(saa * sbb);
}

/// Inverse of x -> x ^ (x >> shift).
std::uint64_t InvertXorShift(std::uint64_t y, int shift) {
  std::uint64_t x = y;
  for (int i = 0; i < 64 / shift + 1; ++i) x = y ^ (x >> shift);
  return x;
}

/// Inverse of an odd number modulo 2^64 (Newton iteration).
std::uint64_t InverseOdd(std::uint64_t a) {
  std::uint64_t x = a;  // correct to 3 bits
  for (int i = 0; i < 6; ++i) x *= 2 - a * x;
  return x;
}

/// Independent inverse of the SplitMix64 finaliser (as documented for MixBits).
std::uint64_t UnmixBits(std::uint64_t z) {
  z = InvertXorShift(z, 31);
  z *= InverseOdd(0x94D049BB133111EBULL);
  z = InvertXorShift(z, 27);
  z *= InverseOdd(0xBF58476D1CE4E5B9ULL);
  z = InvertXorShift(z, 30);
  return z - kGolden;
}

TEST(CounterBasedNormalTest, SameKeyGivesTheSameValueInAnyOrder) {
  std::vector<double> forward;
  for (std::uint64_t c = 0; c < 100; ++c) forward.push_back(CounterBasedNormal(7, c, 3));
  for (int c = 99; c >= 0; --c) {
    const double again = CounterBasedNormal(7, static_cast<std::uint64_t>(c), 3);
    // Bitwise identical (== would also accept -0.0 for 0.0).
    EXPECT_EQ(std::memcmp(&again, &forward[c], sizeof(double)), 0) << "counter " << c;
    ASSERT_TRUE(std::isfinite(again));
  }
  // Each key component matters.
  EXPECT_NE(CounterBasedNormal(7, 5, 3), CounterBasedNormal(8, 5, 3));
  EXPECT_NE(CounterBasedNormal(7, 5, 3), CounterBasedNormal(7, 6, 3));
  EXPECT_NE(CounterBasedNormal(7, 5, 3), CounterBasedNormal(7, 5, 4));
}

TEST(CounterBasedNormalTest, MomentsAreThoseOfAStandardNormal) {
  const Moments m = ComputeMoments(Samples(kSeed, 0));
  const double n = kSamples;
  // Standard errors for a normal sample: mean 1/sqrt(n), variance sqrt(2/n), skewness sqrt(6/n),
  // kurtosis sqrt(24/n).
  EXPECT_NEAR(m.mean, 0.0, 4.0 / std::sqrt(n));
  EXPECT_NEAR(m.variance, 1.0, 4.0 * std::sqrt(2.0 / n));
  EXPECT_NEAR(m.skewness, 0.0, 5.0 * std::sqrt(6.0 / n));
  EXPECT_NEAR(m.kurtosis, 3.0, 5.0 * std::sqrt(24.0 / n));
}

TEST(CounterBasedNormalTest, MomentsHoldForOtherSeedsAndStreams) {
  for (std::uint64_t seed : {0ULL, 1ULL, 2ULL, 0xFFFFFFFFFFFFFFFFULL}) {
    for (std::uint64_t stream : {0ULL, 1ULL, 2ULL}) {
      const Moments m = ComputeMoments(Samples(seed, stream));
      EXPECT_NEAR(m.mean, 0.0, 4.5 / std::sqrt(kSamples)) << "seed " << seed << " stream " << stream;
      EXPECT_NEAR(m.variance, 1.0, 4.5 * std::sqrt(2.0 / kSamples)) << "seed " << seed << " stream " << stream;
    }
  }
}

TEST(CounterBasedNormalTest, EmpiricalCdfMatchesTheNormalCdf) {
  std::vector<double> x = Samples(kSeed, 2);
  const double n = kSamples;
  for (double q : {-3.0, -1.96, -1.0, 0.0, 1.0, 1.96, 3.0}) {
    const double expected = Phi(q);
    const double fraction = static_cast<double>(std::count_if(x.begin(), x.end(), [q](double v) { return v < q; })) / n;
    EXPECT_NEAR(fraction, expected, 4.0 * std::sqrt(expected * (1.0 - expected) / n)) << "quantile " << q;
  }
  // Kolmogorov-Smirnov statistic; 1.95 / sqrt(n) is the 0.1 % critical value.
  std::sort(x.begin(), x.end());
  double d = 0.0;
  for (int i = 0; i < kSamples; ++i) {
    const double f = Phi(x[i]);
    d = std::max({d, (i + 1) / n - f, f - i / n});
  }
  EXPECT_LT(d, 1.95 / std::sqrt(n));
}

TEST(CounterBasedNormalTest, DistinctStreamsCountersAndSeedsAreUncorrelated) {
  const double bound = 4.0 / std::sqrt(static_cast<double>(kSamples));
  const auto s0 = Samples(kSeed, 0);
  // The noise injector uses streams 2 i and 2 i + 1 for component i.
  for (std::uint64_t stream : {1ULL, 2ULL, 3ULL, 4ULL}) {
    EXPECT_LT(std::abs(Correlation(s0, Samples(kSeed, stream))), bound) << "stream " << stream;
  }
  // Lag-1 and lag-2 in the counter (consecutive ticks).
  for (std::uint64_t lag : {1ULL, 2ULL}) {
    EXPECT_LT(std::abs(Correlation(s0, Samples(kSeed, 0, lag))), bound) << "lag " << lag;
  }
  // Neighbouring seeds (runs of a sweep use seeds 1, 2, 3).
  EXPECT_LT(std::abs(Correlation(Samples(1, 0), Samples(2, 0))), bound);
  EXPECT_LT(std::abs(Correlation(Samples(2, 0), Samples(3, 0))), bound);
  // Stream of one seed against the same stream of the next seed, shifted by one counter.
  EXPECT_LT(std::abs(Correlation(Samples(1, 0, 1), Samples(2, 0))), bound);
}

TEST(CounterBasedNormalTest, MixBitsIsTheSplitMix64Finaliser) {
  // Published SplitMix64 outputs for state 0 (state advances by the golden gamma before mixing).
  EXPECT_EQ(MixBits(0), 0xE220A8397B1DCDAFULL);
  EXPECT_EQ(MixBits(kGolden), 0x6E789E6AA1B965F4ULL);
  EXPECT_EQ(MixBits(2 * kGolden), 0x06C45D188009454FULL);
}

TEST(CounterBasedNormalTest, MixBitsIsABijection) {
  constexpr int kInputs = 100000;
  std::unordered_set<std::uint64_t> seen;
  seen.reserve(2 * kInputs);
  std::uint64_t collisions = 0;
  for (int i = 0; i < kInputs; ++i) {
    // Consecutive small values and values that differ only in the high bits.
    const std::uint64_t x = (i % 2 == 0) ? static_cast<std::uint64_t>(i) : static_cast<std::uint64_t>(i) << 40;
    const std::uint64_t y = MixBits(x);
    if (!seen.insert(y).second) ++collisions;
    ASSERT_EQ(UnmixBits(y), x) << "input " << x;
  }
  EXPECT_EQ(collisions, 0u);
  EXPECT_EQ(seen.size(), static_cast<std::size_t>(kInputs));
}

}  // namespace
}  // namespace idlearn
