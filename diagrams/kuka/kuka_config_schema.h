#pragma once
/// @file
/// The configuration keys of the KUKA study: names, ranges, defaults and cross-key checks.

#include "diagrams/config_schema.h"
#include "diagrams/kuka/kuka_config.h"

namespace idlearn {

/// Every key of KukaConfig (e.g. "policy", "noise.torque_bias_nm", "plant.payload.com_m"), with its range.
const ConfigSchema<KukaConfig>& KukaConfigSchema();

}  // namespace idlearn
