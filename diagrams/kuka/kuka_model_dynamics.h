#pragma once
/// @file
/// Which implementation computes the KUKA controller's rigid-body model (key `model.dynamics`).

#include <memory>
#include <string>

#include "blocks/models/inverse_dynamics_model.h"
#include "solvers/rigid_body_chain.h"

namespace idlearn {

/// The implementation of tau = M_hat(q) qdd + h_hat(q, qdot) for the feedforward, the offset step and the
/// GP target. Both compute the same rigid-body dynamics of the model chain (to rounding, about 1e-13 N m).
enum class ModelDynamics {
  kNewtonEuler,  ///< RecursiveNewtonEulerModel: recursive Newton-Euler on fixed-size vectors (fast)
  kSimbody,      ///< ChainInverseDynamicsModel: Simbody's kinematics realized per call
};

/// "newton_euler" or "simbody".
std::string ModelDynamicsName(ModelDynamics dynamics);
/// Inverse of ModelDynamicsName; throws std::invalid_argument listing the names.
ModelDynamics ParseModelDynamics(const std::string& name);
/// The controller's model of `chain` computed by `dynamics`. Throws std::invalid_argument for an invalid chain.
std::shared_ptr<const InverseDynamicsModel> MakeControllerModel(ModelDynamics dynamics, const RigidBodyChain& chain);

}  // namespace idlearn
