#pragma once
/// @file
/// Views of a Context's flat storage as Eigen vectors (no copies, no allocation).

#include <Eigen/Core>

namespace idlearn {

/// Writable view of a contiguous run of doubles.
using VectorView = Eigen::Map<Eigen::VectorXd>;
/// Read-only view of a contiguous run of doubles.
using ConstVectorView = Eigen::Map<const Eigen::VectorXd>;

}  // namespace idlearn
