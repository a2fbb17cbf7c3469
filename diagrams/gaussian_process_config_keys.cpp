#include "diagrams/gaussian_process_config_keys.h"

namespace idlearn {

void CheckGaussianProcessKeys(const GaussianProcessErrorModel::Params& gp, const std::string& source) {
  if (gp.min_points > gp.window_size) {
    throw ConfigError(source + ": key 'gp.min_points' (" + std::to_string(gp.min_points) +
                      ") must be in [2, gp.window_size = " + std::to_string(gp.window_size) + "]");
  }
  const auto& lo = gp.hyperparameters.lower;
  const auto& hi = gp.hyperparameters.upper;
  const auto& in = gp.initial;
  auto check = [&](const char* name, double l, double v, double h) {
    if (l > h) throw ConfigError(source + ": key 'gp.lower." + name + "' must be <= gp.upper." + name);
    if (v < l || v > h) {
      throw ConfigError(source + ": key 'gp.initial." + std::string(name) + "' (" + FormatConfigReal(v) +
                        ") must lie in [gp.lower, gp.upper] = [" + FormatConfigReal(l) + ", " + FormatConfigReal(h) +
                        "]");
    }
  };
  check("noise_std", lo.noise_std, in.noise_std, hi.noise_std);
  const Eigen::VectorXd& floors = gp.noise_floor_per_joint;
  for (Eigen::Index k = 0; k < floors.size(); ++k) {
    if (floors[k] > 0.0 && (floors[k] > in.noise_std || floors[k] > hi.noise_std)) {
      throw ConfigError(source + ": key 'gp.lower.noise_std_per_joint' entry " + std::to_string(k) + " (" +
                        FormatConfigReal(floors[k]) + ") must be <= gp.initial.noise_std (" +
                        FormatConfigReal(in.noise_std) + ") and gp.upper.noise_std (" + FormatConfigReal(hi.noise_std) +
                        ")");
    }
  }
  check("signal_std", lo.signal_std, in.signal_std, hi.signal_std);
  check("length_scale", lo.length_scale, in.length_scale, hi.length_scale);
}

}  // namespace idlearn
