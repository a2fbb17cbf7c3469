#pragma once
/// @file
/// The configuration keys of KukaDisturbances ("noise.*", "plant.friction.*"), shared by the KUKA kinds.

#include <functional>

#include "diagrams/config_schema.h"
#include "diagrams/kuka/kuka_disturbances.h"

namespace idlearn {

/// Declares the noise.* and plant.friction.* keys of `schema` on the disturbances `field` returns.
template <class Config>
void AddKukaDisturbanceKeys(ConfigSchema<Config>& schema, std::function<KukaDisturbances&(Config&)> field) {
  // Bounded to what a 7-DoF arm can mean: torques up to the LWR 4+'s largest limit (176 N m), so that a
  // typo such as 1e300 is a configuration error instead of a run that overflows.
  const ConfigRange torque{0.0, 200.0};
  schema
      .Real("noise.torque_bias_nm", torque, "per-joint torque bias drawn from [-b, b] [N m]",
            [field](Config& c) -> double& { return field(c).torque_bias_nm; })
      .Real("noise.torque_std_nm", torque, "Gaussian torque noise std [N m]",
            [field](Config& c) -> double& { return field(c).torque_noise_std_nm; })
      .Real("noise.acceleration_std", ConfigRange{0.0, 1e3},
            "a of the acceleration noise, Gaussian with std a + b |qdd| [rad/s^2]",
            [field](Config& c) -> double& { return field(c).acceleration_noise_std; })
      .Real("noise.acceleration_relative_std", ConfigRange{0.0, 10.0},
            "b of the acceleration noise (std a + b |qdd|) [1]",
            [field](Config& c) -> double& { return field(c).acceleration_noise_relative_std; })
      .Real("noise.encoder_std_rad", ConfigRange{0.0, 1.0}, "Gaussian noise on measured positions [rad]",
            [field](Config& c) -> double& { return field(c).encoder_noise_std_rad; })
      .Boolean("plant.friction.enabled", "per-joint viscous, Coulomb and stiction friction of the true arm",
               [field](Config& c) -> bool& { return field(c).friction_enabled; })
      .Real("plant.friction.scale", ConfigRange{0.0, 100.0}, "multiplies every friction coefficient",
            [field](Config& c) -> double& { return field(c).friction_scale; });
}

}  // namespace idlearn
