#pragma once
/// @file
/// INTERNAL to plants/: the Simbody model of a RigidBodyChain, shared by ChainPlant and
/// ChainInverseDynamicsModel. Includes Simbody headers (through plants/simbody_model.h), so it may be
/// included ONLY by plants/*.cpp.

#include <Eigen/Core>
#include <memory>

#include "plants/simbody_model.h"
#include "solvers/rigid_body_chain.h"
#include "solvers/rigid_body_chain_check.h"

namespace idlearn {

/// A fresh Simbody model of `chain` (not yet prepared): ground = the base frame; per joint a Pin
/// (revolute) or Slider (prismatic) mobilizer whose axis is the joint axis, at the joint origin in the
/// parent link frame, carrying the link with MassProperties about its origin; Force::Gravity with the
/// chain's gravity vector (also set as the model's uniform_gravity_m_per_s2, its only force element, so a
/// SimbodyPlant of it uses the tree dynamics). If `payload_mass_kg` > 0, a point mass at `payload_com_m` (m, in the
/// last link frame) is welded to the last link. Precondition: CheckRigidBodyChain(chain) passed.
std::unique_ptr<SimbodyModel> BuildChainSimbodyModel(const RigidBodyChain& chain, double payload_mass_kg = 0.0,
                                                     const Eigen::Vector3d& payload_com_m = Eigen::Vector3d::Zero());

}  // namespace idlearn
