#pragma once
/// @file
/// INTERNAL to plants/: the Simbody system behind a SimbodyPlant. Includes Simbody headers, so it may be
/// included ONLY by plants/*.cpp (compiled without NDEBUG, see docs on build flags); never by a header
/// or by code outside plants/.

#include "Simbody.h"

namespace idlearn {

/// Owns a Simbody MultibodySystem with a matter subsystem, a general force subsystem and a
/// Force::DiscreteForces element through which SimbodyPlant applies generalized forces. A concrete
/// plant's .cpp creates one, adds its bodies, mobilizers and any further force elements (e.g. gravity)
/// to `matter` and `forces`, and hands it to SimbodyPlant's protected constructor, which realizes the
/// topology and fills `default_state`. Not copyable or movable (the subsystem handles refer to `system`).
struct SimbodyModel {
  SimbodyModel() : matter(system), forces(system), applied_forces(forces, matter) {}
  SimbodyModel(const SimbodyModel&) = delete;
  SimbodyModel& operator=(const SimbodyModel&) = delete;

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  /// Holds the generalized forces tau - f(u) in each State (set by SimbodyPlant).
  SimTK::Force::DiscreteForces applied_forces;
  /// The default State realized to Stage::Model; written once by SimbodyPlant's constructor, then
  /// copied into each Context's workspace.
  SimTK::State default_state;
};

}  // namespace idlearn
