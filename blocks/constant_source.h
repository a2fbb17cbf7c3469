#pragma once
/// @file
/// A constant signal, e.g. a fixed set-point or torque.

#include <Eigen/Core>

#include "blocks/framework/block.h"

namespace idlearn {

/// Output "value" = a fixed vector (reading no input, no state).
class ConstantSource final : public Block {
 public:
  /// Throws std::invalid_argument for an empty or non-finite `value`.
  explicit ConstantSource(const Eigen::VectorXd& value);

 private:
  void CalcValue(const BlockContext& context, VectorView out) const;
  Eigen::VectorXd value_;
};

}  // namespace idlearn
