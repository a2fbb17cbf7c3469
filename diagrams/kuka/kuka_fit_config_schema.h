#pragma once
/// @file
/// The configuration keys of the KUKA rigid-body fit ("kuka_fit"): names, ranges, defaults and cross-key checks.

#include "diagrams/config_schema.h"
#include "diagrams/kuka/kuka_fit_config.h"

namespace idlearn {

/// Every key of KukaFitConfig (e.g. "excitation.amplitude_rad", "fit.prior_weight", "model.mass_scale").
const ConfigSchema<KukaFitConfig>& KukaFitConfigSchema();

}  // namespace idlearn
