#pragma once
/// @file
/// INTERNAL to plants/: the Simbody system behind a SimbodyPlant. Includes Simbody headers, so it may be
/// included ONLY by plants/*.cpp (compiled without NDEBUG, which Debian's Simbody requires); never by a
/// header or by code outside plants/.

#include <Eigen/Core>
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

/// Realizes `model`'s topology and Model stage and fills its default state and tree indexing (the fields
/// marked "written by SimbodyPlant"). Throws std::invalid_argument for a system SimbodyPlant does not
/// support: no mobilities, nq != nu, constraints, or auxiliary continuous state (z).
void PrepareSimbodyModel(SimbodyModel& model);

/// For mobilized body `body` (>= 1) of a prepared `model` at `state` (realized to at least
/// Stage::Position): writes rows 6 body .. 6 body + 5 of `jacobian` (6 num_bodies x n), the spatial
/// velocity [angular; linear] of the body origin in Ground per unit u, from its parent's rows (which must
/// already be written; Ground's rows stay zero), and `inertia`, the body's spatial inertia about its
/// origin in Ground axes [[I_o, m S(c)], [-m S(c), m 1]] (c: origin to COM). Allocation-free.
void CalcBodyJacobianAndInertia(const SimbodyModel& model, const SimTK::State& state, int body,
                                Eigen::MatrixXd& jacobian, Eigen::Matrix<double, 6, 6>& inertia);

}  // namespace idlearn
