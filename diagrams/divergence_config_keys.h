#pragma once
/// @file
/// The configuration keys of DivergenceBounds ("divergence.max_abs_position", ...), shared by the scenario
/// kinds that stop a diverging run.

#include <functional>

#include "diagrams/config_schema.h"
#include "diagrams/divergence_bounds.h"

namespace idlearn {

/// Declares the divergence.* keys of `schema` on the bounds `bounds` returns.
template <class Config>
void AddDivergenceKeys(ConfigSchema<Config>& schema, std::function<DivergenceBounds&(Config&)> bounds) {
  const ConfigRange positive = ConfigRange::Positive();
  schema
      .Real("divergence.max_abs_position", positive,
            "a run whose |joint position| exceeds this (or is not finite) stops as diverged [m or rad]",
            [bounds](Config& c) -> double& { return bounds(c).max_abs_position; })
      .Real("divergence.max_abs_velocity", positive,
            "a run whose |joint velocity| exceeds this (or is not finite) stops as diverged [m/s or rad/s]",
            [bounds](Config& c) -> double& { return bounds(c).max_abs_velocity; })
      .Real("divergence.max_abs_torque", positive,
            "a run whose |commanded torque|, |w| or |Psi| exceeds this (or is not finite) stops as diverged "
            "[N or N m]",
            [bounds](Config& c) -> double& { return bounds(c).max_abs_torque; });
}

}  // namespace idlearn
