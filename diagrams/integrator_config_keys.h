#pragma once
/// @file
/// The configuration keys of the plant's SUNDIALS integrator ("integrator.kind", ...), shared by every
/// scenario kind.

#include <functional>
#include <string>

#include "diagrams/config_schema.h"
#include "solvers/ode_integrator.h"

namespace idlearn {

/// Declares the integrator.* keys of `schema` on the settings `integrator` returns.
template <class Config>
void AddIntegratorKeys(ConfigSchema<Config>& schema, std::function<IntegratorSettings&(Config&)> integrator) {
  schema
      .Choice(
          "integrator.kind", "arkode, cvode_adams, cvode_bdf", "SUNDIALS method for the plant",
          [integrator](Config& c, const std::string& v) { integrator(c).kind = ParseIntegratorKind(v); },
          [integrator](const Config& c) {
            Config copy = c;
            return IntegratorKindName(integrator(copy).kind);
          })
      .Real("integrator.relative_tolerance", ConfigRange{0.0, 1.0, true, true}, "relative tolerance",
            [integrator](Config& c) -> double& { return integrator(c).relative_tolerance; })
      .Real("integrator.absolute_tolerance", ConfigRange::Positive(), "absolute tolerance [state units]",
            [integrator](Config& c) -> double& { return integrator(c).absolute_tolerance; });
}

}  // namespace idlearn
