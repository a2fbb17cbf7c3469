#pragma once
/// @file
/// The configuration keys of the planar study: names, ranges, defaults and cross-key checks.

#include "diagrams/config_schema.h"
#include "diagrams/planar/planar_config.h"

namespace idlearn {

/// Every key of PlanarConfig (e.g. "gp.window_size", "plant.friction.static"), with its range and meaning.
const ConfigSchema<PlanarConfig>& PlanarConfigSchema();

}  // namespace idlearn
