#pragma once
/// @file
/// The validity check of a RigidBodyChain, shared by every model built from one (the Simbody plants and
/// models, the recursive Newton-Euler model).

#include "solvers/rigid_body_chain.h"

namespace idlearn {

/// Throws std::invalid_argument, prefixed by `who` and naming the joint, unless `chain` has >= 1 joint,
/// finite origins, orthonormal rotations (tolerance 1e-9), unit axes (|norm - 1| <= 1e-6), link masses
/// > 0, symmetric positive definite COM inertias, and a finite gravity vector.
void CheckRigidBodyChain(const RigidBodyChain& chain, const char* who);

}  // namespace idlearn
