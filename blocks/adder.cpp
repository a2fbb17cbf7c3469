#include "blocks/adder.h"

#include <stdexcept>
#include <string>

namespace idlearn {

Adder::Adder(int num_inputs, int size) {
  if (num_inputs < 1) throw std::invalid_argument("Adder: num_inputs must be >= 1");
  for (int i = 0; i < num_inputs; ++i) terms_.push_back(DeclareInputPort("u" + std::to_string(i), size));
  DeclareOutputPort("sum", size, &Adder::CalcSum);
}

void Adder::CalcSum(const BlockContext& context, VectorView out) const {
  out = context.input(terms_[0]);
  for (std::size_t i = 1; i < terms_.size(); ++i) out += context.input(terms_[i]);
}

}  // namespace idlearn
