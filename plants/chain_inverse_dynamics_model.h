#pragma once
/// @file
/// The rigid-body inverse dynamics of a RigidBodyChain (Simbody, no friction): the controller's model.

#include <Eigen/Core>
#include <memory>

#include "blocks/models/inverse_dynamics_model.h"
#include "solvers/rigid_body_chain.h"

namespace idlearn {

struct SimbodyModel;  // plants/simbody_model.h, visible only to plants/*.cpp

/// tau = M(q) qdd + h(q, qdot) of a RigidBodyChain, h = Coriolis/centrifugal + gravity (the chain's
/// gravity vector); no friction, no payload. Units per joint: rad, rad/s, rad/s^2, N m (revolute) or m,
/// m/s, m/s^2, N (prismatic). A fitted model is the same class built from a chain whose link inertias
/// were replaced. Immutable; thread-safe with one workspace per thread.
class ChainInverseDynamicsModel final : public InverseDynamicsModel {
 public:
  /// Builds the Simbody model of `chain`. Throws std::invalid_argument naming the joint if the chain is
  /// invalid (no joints, a non-unit axis, a link mass <= 0, an inertia that is not symmetric positive
  /// definite, non-finite values).
  explicit ChainInverseDynamicsModel(const RigidBodyChain& chain);
  ~ChainInverseDynamicsModel() override;

  using InverseDynamicsModel::CalcTorque;  // the allocating overload for tools and tests

  int num_joints() const override { return chain_.num_joints(); }
  const RigidBodyChain& chain() const { return chain_; }

  /// A Simbody System and State of its own, plus preallocated buffers (needed by CalcTorque).
  std::unique_ptr<BlockWorkspace> MakeWorkspace() const override;
  /// Writes tau = M(q) qdd + h(q, qdot): sets q and u in the workspace's State in place, realizes it to
  /// Stage::Dynamics (allocation-free) and sums J_b^T (Phi_b J_b qdd + C_b - F_b) over the links from
  /// Simbody's cached kinematics (Simbody's own inverse dynamics allocates on every call).
  /// Allocation-free. Preconditions: `workspace` comes from this model's MakeWorkspace() and every vector
  /// has num_joints() entries; throws std::invalid_argument otherwise (a size mismatch, a null or foreign
  /// workspace).
  void CalcTorque(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qdot,
                  const Eigen::Ref<const Eigen::VectorXd>& qdd, Eigen::Ref<Eigen::VectorXd> tau,
                  BlockWorkspace* workspace) const override;

  /// M(q) (n x n, kg m^2 / kg), from Simbody's calcM. Allocates (tools and tests). Throws
  /// std::invalid_argument if q.size() != n.
  Eigen::MatrixXd CalcMassMatrix(const Eigen::Ref<const Eigen::VectorXd>& q) const;
  /// The torque that holds the arm still at q against gravity (= h(q, 0) = CalcTorque(q, 0, 0)), N m / N.
  /// Allocates. Throws std::invalid_argument if q.size() != n.
  Eigen::VectorXd CalcGravityTorque(const Eigen::Ref<const Eigen::VectorXd>& q) const;

 private:
  void CheckSize(const char* method, const char* what, Eigen::Index size) const;

  RigidBodyChain chain_;
  std::unique_ptr<const SimbodyModel> model_;  ///< for CalcMassMatrix and as the workspaces' template
};

}  // namespace idlearn
