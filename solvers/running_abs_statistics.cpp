#include "solvers/running_abs_statistics.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace idlearn {

RunningAbsStatistics::RunningAbsStatistics(int width) {
  if (width < 1) throw std::invalid_argument("RunningAbsStatistics: width must be >= 1, got " + std::to_string(width));
  sums_ = Eigen::VectorXd::Zero(width);
}

void RunningAbsStatistics::Accumulate(int j, double magnitude) {
  sums_[j] += magnitude;
  if (magnitude > max_ || std::isnan(magnitude)) max_ = std::isnan(max_) ? max_ : magnitude;
}

void RunningAbsStatistics::Add(const Eigen::Ref<const Eigen::VectorXd>& values) {
  for (int j = 0; j < width(); ++j) Accumulate(j, std::abs(values[j]));
  ++samples_;
}

void RunningAbsStatistics::AddDifference(const Eigen::Ref<const Eigen::VectorXd>& a,
                                         const Eigen::Ref<const Eigen::VectorXd>& b) {
  for (int j = 0; j < width(); ++j) Accumulate(j, std::abs(a[j] - b[j]));
  ++samples_;
}

double RunningAbsStatistics::Mean() const {
  if (samples_ == 0) return std::numeric_limits<double>::quiet_NaN();
  double total = 0.0;
  for (int j = 0; j < width(); ++j) total += sums_[j];
  return total / (static_cast<double>(samples_) * static_cast<double>(width()));
}

Eigen::VectorXd RunningAbsStatistics::MeanPerComponent() const {
  if (samples_ == 0) return Eigen::VectorXd::Constant(width(), std::numeric_limits<double>::quiet_NaN());
  return sums_ / static_cast<double>(samples_);
}

}  // namespace idlearn
