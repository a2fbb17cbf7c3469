#include "solvers/running_abs_statistics.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <stdexcept>

namespace idlearn {
namespace {

TEST(RunningAbsStatisticsTest, MeansAndMaximumEqualThoseOfTheWholeSampleMatrix) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Random(37, 3);
  const Eigen::MatrixXd b = Eigen::MatrixXd::Random(37, 3);
  RunningAbsStatistics magnitude(3), difference(3);
  for (int k = 0; k < a.rows(); ++k) {
    magnitude.Add(a.row(k).transpose());
    difference.AddDifference(a.row(k).transpose(), b.row(k).transpose());
  }
  EXPECT_EQ(magnitude.samples(), 37);
  EXPECT_NEAR(magnitude.Mean(), a.cwiseAbs().mean(), 1e-15);
  EXPECT_NEAR(difference.Mean(), (a - b).cwiseAbs().mean(), 1e-15);
  EXPECT_LT((magnitude.MeanPerComponent() - a.cwiseAbs().colwise().mean().transpose()).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_EQ(difference.Max(), (a - b).cwiseAbs().maxCoeff());
}

TEST(RunningAbsStatisticsTest, NoSamplesGiveNanMeansAndANanSampleANanMaximum) {
  RunningAbsStatistics statistics(2);
  EXPECT_TRUE(std::isnan(statistics.Mean()));
  EXPECT_TRUE(std::isnan(statistics.MeanPerComponent()[1]));
  EXPECT_EQ(statistics.Max(), 0.0);
  statistics.Add(Eigen::Vector2d(1.0, std::nan("")));
  statistics.Add(Eigen::Vector2d(5.0, 2.0));
  EXPECT_TRUE(std::isnan(statistics.Max()));
  EXPECT_EQ(statistics.MeanPerComponent()[0], 3.0);
  EXPECT_THROW(RunningAbsStatistics(0), std::invalid_argument);
}

}  // namespace
}  // namespace idlearn
