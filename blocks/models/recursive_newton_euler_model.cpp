#include "blocks/models/recursive_newton_euler_model.h"

#include <stdexcept>
#include <vector>

#include "solvers/newton_euler.h"
#include "solvers/rigid_body_chain_check.h"

namespace idlearn {
namespace {

/// The outward pass's link motion for one Context.
class RecursiveNewtonEulerWorkspace final : public BlockWorkspace {
 public:
  RecursiveNewtonEulerWorkspace(const RecursiveNewtonEulerModel* owner, int num_joints)
      : owner(owner), motion(num_joints) {}

  const RecursiveNewtonEulerModel* owner;
  std::vector<LinkMotion> motion;
};

const RigidBodyChain& Validated(const RigidBodyChain& chain) {
  CheckRigidBodyChain(chain, "RecursiveNewtonEulerModel");
  return chain;
}

}  // namespace

RecursiveNewtonEulerModel::RecursiveNewtonEulerModel(const RigidBodyChain& chain) : chain_(Validated(chain)) {}

std::unique_ptr<BlockWorkspace> RecursiveNewtonEulerModel::MakeWorkspace() const {
  return std::make_unique<RecursiveNewtonEulerWorkspace>(this, num_joints());
}

void RecursiveNewtonEulerModel::CalcTorque(const Eigen::Ref<const Eigen::VectorXd>& q,
                                           const Eigen::Ref<const Eigen::VectorXd>& qdot,
                                           const Eigen::Ref<const Eigen::VectorXd>& qdd,
                                           Eigen::Ref<Eigen::VectorXd> tau, BlockWorkspace* workspace) const {
  auto* ws = dynamic_cast<RecursiveNewtonEulerWorkspace*>(workspace);
  if (ws == nullptr || ws->owner != this) {
    throw std::invalid_argument(
        "RecursiveNewtonEulerModel: CalcTorque needs a workspace from this model's MakeWorkspace()");
  }
  CalcNewtonEulerTorque(chain_, q, qdot, qdd, ws->motion, tau, "RecursiveNewtonEulerModel: CalcTorque");
}

}  // namespace idlearn
