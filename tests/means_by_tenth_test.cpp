#include "solvers/means_by_tenth.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace idlearn {
namespace {

TEST(MeansByTenthTest, SampleKOfNGoesToTenthFloorTenKOverN) {
  // 23 samples of value k: tenths hold samples {0,1,2}, {3,4}, {5,6}, {7,8,9}, ... (floor(10 k / 23)).
  MeansByTenth means(23);
  for (int k = 0; k < 23; ++k) means.Add(k, 2.0 * k, 2);  // two values summing to 2k: mean k
  const auto tenths = means.Means();
  EXPECT_DOUBLE_EQ(tenths[0], 1.0);   // (0 + 1 + 2) / 3
  EXPECT_DOUBLE_EQ(tenths[1], 3.5);   // (3 + 4) / 2
  EXPECT_DOUBLE_EQ(tenths[3], 8.0);   // (7 + 8 + 9) / 3
  EXPECT_DOUBLE_EQ(tenths[9], 21.5);  // (21 + 22) / 2
  means.Add(23, 1e9, 1);              // outside the run: ignored
  means.Add(-1, 1e9, 1);
  EXPECT_EQ(means.Means(), tenths);
}

TEST(MeansByTenthTest, TenthsWithoutSamplesAreNan) {
  MeansByTenth means(4);
  for (int k = 0; k < 4; ++k) means.Add(k, 1.0, 1);
  int empty = 0;
  for (const double mean : means.Means()) empty += std::isnan(mean) ? 1 : 0;
  EXPECT_EQ(empty, 6);
  EXPECT_THROW(MeansByTenth(0), std::invalid_argument);
}

}  // namespace
}  // namespace idlearn
