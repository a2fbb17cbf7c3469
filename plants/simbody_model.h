#pragma once
/// @file
/// INTERNAL to plants/: the Simbody system behind a SimbodyPlant. Includes Simbody headers, so it may be
/// included ONLY by plants/*.cpp (compiled without NDEBUG, which Debian's Simbody requires); never by a
/// header or by code outside plants/.

#include <vector>

#include "Simbody.h"

namespace idlearn {

/// Owns a Simbody MultibodySystem with a matter subsystem, a general force subsystem and a
/// Force::DiscreteForces element (used by SimbodyPlant's reference forward dynamics). A concrete plant's
/// .cpp creates one, adds its bodies, mobilizers and any further force elements (gravity, springs, ...)
/// to `matter` and `forces`, and hands it to SimbodyPlant's protected constructor, which realizes the
/// topology and fills the fields below marked "written by SimbodyPlant". Not copyable or movable (the
/// subsystem handles refer to `system`).
struct SimbodyModel {
  SimbodyModel() : matter(system), forces(system), applied_forces(forces, matter) {}
  SimbodyModel(const SimbodyModel&) = delete;
  SimbodyModel& operator=(const SimbodyModel&) = delete;

  SimTK::MultibodySystem system;
  SimTK::SimbodyMatterSubsystem matter;
  SimTK::GeneralForceSubsystem forces;
  /// Generalized forces for Simbody's own forward dynamics (zero in the workspaces' States).
  SimTK::Force::DiscreteForces applied_forces;

  /// Written by SimbodyPlant: the default State realized to Stage::Model (copied into each workspace).
  SimTK::State default_state;
  /// Written by SimbodyPlant, per mobilized body (index 0 is Ground; parents precede children): the
  /// parent's index, and the first u index and number of u of the body's mobilizer.
  std::vector<int> parent;
  std::vector<int> u_begin;
  std::vector<int> u_count;
};

}  // namespace idlearn
