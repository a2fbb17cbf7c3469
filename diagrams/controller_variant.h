#pragma once
/// @file
/// Which learned terms a provided scenario's controller adds to the rigid-body feedforward.

#include <string>

namespace idlearn {

/// The controller variants the paper compares.
enum class ControllerVariant {
  kNone,     ///< tau = tau_rbd (no feedback terms: the paper's Fig. 1 drift)
  kConst,    ///< tau = tau_rbd + w (adaptive offset only)
  kGpConst,  ///< tau = tau_rbd + w + Psi (offset plus GP error model)
};

/// "NONE", "CONST" or "GP+CONST".
std::string VariantName(ControllerVariant variant);
/// Inverse of VariantName; throws std::invalid_argument listing the allowed names.
ControllerVariant ParseVariant(const std::string& name);

}  // namespace idlearn
