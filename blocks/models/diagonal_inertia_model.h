#pragma once
/// @file
/// M_hat = diag(m), h_hat = 0: the planar study's approximate model (eq. 13: M_hat = 2.5 I).

#include <Eigen/Core>

#include "blocks/models/inverse_dynamics_model.h"

namespace idlearn {

/// Constant diagonal inertia, no velocity or gravity terms: tau = diag(inertia) qdd.
class DiagonalInertiaModel final : public InverseDynamicsModel {
 public:
  /// `inertia` [kg or kg m^2], every entry finite and > 0 (throws std::invalid_argument otherwise).
  explicit DiagonalInertiaModel(const Eigen::VectorXd& inertia);
  using InverseDynamicsModel::CalcTorque;  // the allocating overload for tools and tests

  int num_joints() const override { return static_cast<int>(inertia_.size()); }
  void CalcTorque(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Ref<const Eigen::VectorXd>& qdot,
                  const Eigen::Ref<const Eigen::VectorXd>& qdd, Eigen::Ref<Eigen::VectorXd> tau,
                  BlockWorkspace* workspace) const override;

 private:
  Eigen::VectorXd inertia_;
};

}  // namespace idlearn
