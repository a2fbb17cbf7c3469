#include "blocks/constant_source.h"

#include <stdexcept>

namespace idlearn {

ConstantSource::ConstantSource(const Eigen::VectorXd& value) : value_(value) {
  if (value_.size() < 1 || !value_.allFinite()) {
    throw std::invalid_argument("ConstantSource: value must have >= 1 entries, each finite");
  }
  DeclareOutputPort("value", static_cast<int>(value_.size()), &ConstantSource::CalcValue, DependsOn::Nothing());
}

void ConstantSource::CalcValue(const BlockContext&, VectorView out) const { out = value_; }

}  // namespace idlearn
