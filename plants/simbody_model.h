#pragma once
/// @file
/// INTERNAL to plants/: the Simbody system behind a SimbodyPlant. Includes Simbody headers, so it may be
/// included ONLY by plants/*.cpp (compiled without NDEBUG, which Debian's Simbody requires); never by a
/// header or by code outside plants/.

#include <Eigen/Core>
#include <optional>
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

  /// Set by the model's builder if the model's only force element (besides `applied_forces`) is a
  /// Force::Gravity of this vector (m/s^2, in Ground): SimbodyPlant may then compute the gravity forces itself
  /// and use its tree dynamics (see `tree_dynamics`). Unset: the force elements are read from Simbody.
  std::optional<Eigen::Vector3d> uniform_gravity_m_per_s2;

  /// Written by SimbodyPlant: the default State realized to Stage::Model (copied into each workspace).
  SimTK::State default_state;
  /// Written by SimbodyPlant, per mobilized body (index 0 is Ground; parents precede children): the
  /// parent's index, and the first u index and number of u of the body's mobilizer.
  std::vector<int> parent;
  std::vector<int> u_begin;
  std::vector<int> u_count;

  /// Written by SimbodyPlant, per mobilized body (index 0, Ground, unused): the constant data of its
  /// mobilizer and body, for the tree dynamics that need no Simbody realization.
  struct TreeBody {
    enum class Joint { kPin, kSlider, kWeld } joint = Joint::kWeld;
    Eigen::Matrix3d R_PF = Eigen::Matrix3d::Identity();  ///< inboard frame F in the parent P
    Eigen::Vector3d p_PF = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R_MB = Eigen::Matrix3d::Identity();  ///< the body frame B in the outboard frame M
    Eigen::Vector3d p_MB = Eigen::Vector3d::Zero();
    double mass = 0.0;                                    ///< kg
    Eigen::Vector3d com_B = Eigen::Vector3d::Zero();      ///< m, in B
    Eigen::Matrix3d inertia_B = Eigen::Matrix3d::Zero();  ///< kg m^2, about B's origin, in B
    /// J_b's columns from this one on are zero: 1 + the largest u index of the body and its ancestors (u
    /// indices follow the body order, parents first).
    int columns = 0;
  };
  std::vector<TreeBody> tree;
  /// Written by SimbodyPlant: true if `uniform_gravity_m_per_s2` is set and every mobilizer is a Pin (about the
  /// common z axis of F and M), a Slider (along the common x axis) or a Weld, with default (not state-dependent)
  /// frames and mass properties: then the forward dynamics can be computed from q and u alone
  /// (CalcTreeForwardDynamics).
  bool tree_dynamics = false;
};

/// Realizes `model`'s topology and Model stage and fills its default state and tree indexing (the fields
/// marked "written by SimbodyPlant"). Throws std::invalid_argument for a system SimbodyPlant does not
/// support: no mobilities, nq != nu, constraints, or auxiliary continuous state (z).
void PrepareSimbodyModel(SimbodyModel& model);

/// Scratch of CalcTreeForwardDynamics for one model (sized by its constructor; allocation-free afterwards).
struct TreeDynamicsWorkspace {
  TreeDynamicsWorkspace(const SimbodyModel& model, int num_mobilities);
  std::vector<Eigen::Matrix3d> R_GB;
  std::vector<Eigen::Vector3d> p_GB, omega, alpha, acceleration;  // of each body origin, in Ground
  Eigen::MatrixXd jacobian;                                       // as CalcBodyJacobianAndInertia's
  Eigen::MatrixXd jacobian_transpose_inertia;                     // n x 6
};

/// M(q) (`mass_matrix`, n x n) and the right-hand side rhs = `generalized_force` - h(q, u), where h are the
/// Coriolis, centrifugal, gyroscopic and gravity generalized forces of a model with `tree_dynamics` (checked by
/// the caller), for positions `q` and speeds `u` (n each): M = sum_b J_b^T Phi_b J_b and h = sum_b J_b^T B_b, with
/// B_b the wrench about body b's origin that its motion at udot = 0 needs against gravity (Newton-Euler).
/// Computed from the model's constant tree data, without a Simbody State. Allocation-free.
void CalcTreeForwardDynamics(const SimbodyModel& model, const double* q, const double* u, TreeDynamicsWorkspace& ws,
                             Eigen::MatrixXd& mass_matrix, Eigen::VectorXd& generalized_force);

/// For mobilized body `body` (>= 1) of a prepared `model` at `state` (realized to at least
/// Stage::Position): writes rows 6 body .. 6 body + 5 of `jacobian` (6 num_bodies x n), the spatial
/// velocity [angular; linear] of the body origin in Ground per unit u, from its parent's rows (which must
/// already be written; Ground's rows stay zero), and `inertia`, the body's spatial inertia about its
/// origin in Ground axes [[I_o, m S(c)], [-m S(c), m 1]] (c: origin to COM). Allocation-free.
void CalcBodyJacobianAndInertia(const SimbodyModel& model, const SimTK::State& state, int body,
                                Eigen::MatrixXd& jacobian, Eigen::Matrix<double, 6, 6>& inertia);

}  // namespace idlearn
