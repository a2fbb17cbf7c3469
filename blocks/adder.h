#pragma once
/// @file
/// Sum of several equally sized signals.

#include <vector>

#include "blocks/framework/block.h"

namespace idlearn {

/// Output "sum" = input "u0" + "u1" + ... (all of `size` values, direct feedthrough).
class Adder final : public Block {
 public:
  /// `num_inputs` >= 1, `size` >= 1.
  Adder(int num_inputs, int size);

 private:
  void CalcSum(const BlockContext& context, VectorView out) const;
  std::vector<InputPort> terms_;
};

}  // namespace idlearn
