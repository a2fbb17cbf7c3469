#pragma once
/// @file
/// Means and maximum of the magnitudes of a vector quantity, accumulated one sample at a time.

#include <Eigen/Core>
#include <cstdint>

namespace idlearn {

/// Running sums of |x_j| for each component j of a vector quantity x sampled once per tick, so that the
/// mean over the samples and components, the mean per component and the maximum need memory of the
/// vector's width only, however many samples a run has. Each component's sum is accumulated in sample
/// order. Add() and AddDifference() allocate nothing.
class RunningAbsStatistics {
 public:
  /// A quantity of `width` >= 1 components (throws std::invalid_argument otherwise).
  explicit RunningAbsStatistics(int width);

  /// Adds the sample |values| (values.size() == width).
  void Add(const Eigen::Ref<const Eigen::VectorXd>& values);
  /// Adds the sample |a - b| (both of size width).
  void AddDifference(const Eigen::Ref<const Eigen::VectorXd>& a, const Eigen::Ref<const Eigen::VectorXd>& b);

  int width() const { return static_cast<int>(sums_.size()); }
  std::int64_t samples() const { return samples_; }
  /// Mean of |x_j| over the samples and components: (sum of the components' sums) / (samples * width);
  /// NaN without samples.
  double Mean() const;
  /// Mean of |x_j| over the samples, per component (NaN entries without samples).
  Eigen::VectorXd MeanPerComponent() const;
  /// Largest |x_j| seen (NaN if a NaN was added; 0 without samples).
  double Max() const { return max_; }

 private:
  void Accumulate(int j, double magnitude);

  Eigen::VectorXd sums_;
  std::int64_t samples_ = 0;
  double max_ = 0.0;
};

}  // namespace idlearn
