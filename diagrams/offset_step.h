#pragma once
/// @file
/// How a provided scenario's offset adapter steps (the paper's step or the inertia-weighted one).

#include <string>

namespace idlearn {

/// The step of OffsetAdapter.
enum class OffsetStep {
  kPaper,            ///< w += eta (qdd_d - qdd_a), the paper's eq. 8
  kInertiaWeighted,  ///< w += eta M_hat(q) (qdd_d - qdd_a): stable on light links at the paper's rates
};

/// "paper" or "inertia_weighted".
std::string OffsetStepName(OffsetStep step);
/// Inverse of OffsetStepName; throws std::invalid_argument listing the names.
OffsetStep ParseOffsetStep(const std::string& name);

}  // namespace idlearn
