#include "plants/chain_plant.h"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>

#include "plants/chain_simbody_model.h"

namespace idlearn {
namespace {

const RigidBodyChain& ValidatedChain(const RigidBodyChain& chain, const ChainPlant::Params& params) {
  CheckRigidBodyChain(chain, "ChainPlant");
  if (!params.friction.empty() && static_cast<int>(params.friction.size()) != chain.num_joints()) {
    throw std::invalid_argument("ChainPlant::Params.friction has " + std::to_string(params.friction.size()) +
                                " entries; needs 0 (frictionless) or one per joint (" +
                                std::to_string(chain.num_joints()) + ")");
  }
  if (params.payload) {
    const ChainPlant::Payload& payload = *params.payload;
    if (!(payload.mass_kg > 0.0) || !std::isfinite(payload.mass_kg)) {
      throw std::invalid_argument("ChainPlant::Params.payload.mass_kg = " + std::to_string(payload.mass_kg) +
                                  " must be finite and > 0 (kg)");
    }
    if (!payload.com_m.allFinite()) throw std::invalid_argument("ChainPlant::Params.payload.com_m must be finite");
    if (!std::isfinite(payload.attach_time_sec)) {
      throw std::invalid_argument("ChainPlant::Params.payload.attach_time_sec must be finite (s)");
    }
  }
  return chain;
}

std::optional<JointFriction> MakeFriction(const ChainPlant::Params& params) {
  if (params.friction.empty()) return std::nullopt;
  return JointFriction(params.friction);
}

std::optional<LaterSimbodyModel> MakePayloadModel(const RigidBodyChain& chain, const ChainPlant::Params& params) {
  if (!params.payload) return std::nullopt;
  const ChainPlant::Payload payload = *params.payload;
  return LaterSimbodyModel{[chain, payload] { return BuildChainSimbodyModel(chain, payload.mass_kg, payload.com_m); },
                           payload.attach_time_sec};
}

}  // namespace

ChainPlant::ChainPlant(const RigidBodyChain& chain) : ChainPlant(chain, Params{}) {}

ChainPlant::ChainPlant(const RigidBodyChain& chain, const Params& params)
    : SimbodyPlant([chain = ValidatedChain(chain, params)] { return BuildChainSimbodyModel(chain); },
                   MakeFriction(params), MakePayloadModel(chain, params)),
      chain_(chain),
      params_(params) {}

}  // namespace idlearn
