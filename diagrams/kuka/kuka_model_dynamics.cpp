#include "diagrams/kuka/kuka_model_dynamics.h"

#include <stdexcept>

#include "blocks/models/recursive_newton_euler_model.h"
#include "plants/chain_inverse_dynamics_model.h"

namespace idlearn {

std::string ModelDynamicsName(ModelDynamics dynamics) {
  return dynamics == ModelDynamics::kNewtonEuler ? "newton_euler" : "simbody";
}

ModelDynamics ParseModelDynamics(const std::string& name) {
  if (name == "newton_euler") return ModelDynamics::kNewtonEuler;
  if (name == "simbody") return ModelDynamics::kSimbody;
  throw std::invalid_argument("unknown model dynamics '" + name + "'; allowed: newton_euler, simbody");
}

std::shared_ptr<const InverseDynamicsModel> MakeControllerModel(ModelDynamics dynamics, const RigidBodyChain& chain) {
  if (dynamics == ModelDynamics::kNewtonEuler) return std::make_shared<RecursiveNewtonEulerModel>(chain);
  return std::make_shared<ChainInverseDynamicsModel>(chain);
}

}  // namespace idlearn
