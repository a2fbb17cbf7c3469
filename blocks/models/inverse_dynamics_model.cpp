#include "blocks/models/inverse_dynamics_model.h"

namespace idlearn {

Eigen::VectorXd InverseDynamicsModel::CalcTorque(const Eigen::Ref<const Eigen::VectorXd>& q,
                                                 const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                                 const Eigen::Ref<const Eigen::VectorXd>& qdd) const {
  const std::unique_ptr<BlockWorkspace> workspace = MakeWorkspace();
  Eigen::VectorXd tau(num_joints());
  CalcTorque(q, qdot, qdd, tau, workspace.get());
  return tau;
}

}  // namespace idlearn
