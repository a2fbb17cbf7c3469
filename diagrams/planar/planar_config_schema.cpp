#include "diagrams/planar/planar_config_schema.h"

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

namespace idlearn {
namespace {

void CheckPlanarCombination(const PlanarConfig& c, const std::string& source) {
  if (c.gp.min_points > c.gp.window_size) {
    throw ConfigError(source + ": key 'gp.min_points' (" + std::to_string(c.gp.min_points) +
                      ") must be in [2, gp.window_size = " + std::to_string(c.gp.window_size) + "]");
  }
  if (c.plant.friction.static_friction < c.plant.friction.coulomb) {
    throw ConfigError(source + ": key 'plant.friction.static' must be >= plant.friction.coulomb");
  }
  const double ticks = c.duration_sec / c.control_period_sec;
  if (ticks > 1e8) throw ConfigError(source + ": duration_sec / control_period_sec must be <= 1e8 ticks");
  const auto& lo = c.gp.hyperparameters.lower;
  const auto& hi = c.gp.hyperparameters.upper;
  const auto& in = c.gp.initial;
  auto check = [&](const char* name, double l, double v, double h) {
    if (l > h) throw ConfigError(source + ": key 'gp.lower." + name + "' must be <= gp.upper." + name);
    if (v < l || v > h) {
      throw ConfigError(source + ": key 'gp.initial." + std::string(name) + "' (" + FormatConfigReal(v) +
                        ") must lie in [gp.lower, gp.upper] = [" + FormatConfigReal(l) + ", " + FormatConfigReal(h) +
                        "]");
    }
  };
  check("noise_std", lo.noise_std, in.noise_std, hi.noise_std);
  check("signal_std", lo.signal_std, in.signal_std, hi.signal_std);
  check("length_scale", lo.length_scale, in.length_scale, hi.length_scale);
}

ConfigSchema<PlanarConfig> MakePlanarConfigSchema() {
  using C = PlanarConfig;
  const ConfigRange positive = ConfigRange::Positive();
  const ConfigRange non_negative = ConfigRange::NonNegative();
  const ConfigRange unit = ConfigRange::UnitInterval();
  ConfigSchema<C> s;
  s.Real("duration_sec", positive, "simulated time [s]", [](C& c) -> double& { return c.duration_sec; })
      .Real("control_period_sec", ConfigRange{0.0, 1.0, true, false}, "control tick [s]",
            [](C& c) -> double& { return c.control_period_sec; })
      .Choice(
          "variant", "NONE, CONST, GP+CONST", "controller: rbd only, + offset w, + offset w and GP Psi",
          [](C& c, const std::string& v) { c.variant = ParseVariant(v); },
          [](const C& c) { return VariantName(c.variant); })
      .Real("learning_rate", non_negative, "offset learning rate eta [N per m/s^2] (eq. 8)",
            [](C& c) -> double& { return c.learning_rate; })
      .Real("offset.smoothing", unit, "beta of w = (1-beta) w + beta w_raw (1 = none)",
            [](C& c) -> double& { return c.offset_smoothing; })
      .Real("noise_std", non_negative, "std of Gaussian noise on measured positions [m]",
            [](C& c) -> double& { return c.noise_std; })
      .Integer(
          "seed", 0, std::numeric_limits<std::int32_t>::max(), "seed of all noise of the run",
          [](C& c, std::int64_t v) { c.seed = v; }, [](const C& c) { return c.seed; })
      .Real("policy.kp", non_negative, "tracking policy position gain [1/s^2]",
            [](C& c) -> double& { return c.policy_kp; })
      .Real("policy.kd", non_negative, "tracking policy velocity gain [1/s]",
            [](C& c) -> double& { return c.policy_kd; })
      .Real("model.mass_kg", positive, "approximate model M_hat = m I (eq. 13) [kg]",
            [](C& c) -> double& { return c.model_mass_kg; })
      .Real("plant.mass_kg", positive, "true plant M = m I (eq. 12) [kg]",
            [](C& c) -> double& { return c.plant.mass_kg; })
      .Boolean("plant.friction.enabled", "unmodelled friction and stiction on",
               [](C& c) -> bool& { return c.plant.enable_friction; })
      .Real("plant.friction.viscous", non_negative, "viscous coefficient b [N s/m]",
            [](C& c) -> double& { return c.plant.friction.viscous; })
      .Real("plant.friction.coulomb", non_negative, "Coulomb level Fc [N]",
            [](C& c) -> double& { return c.plant.friction.coulomb; })
      .Real("plant.friction.static", non_negative, "static (breakaway) level Fs >= Fc [N]",
            [](C& c) -> double& { return c.plant.friction.static_friction; })
      .Real("plant.friction.stribeck_velocity", positive, "Stribeck velocity vs [m/s]",
            [](C& c) -> double& { return c.plant.friction.stribeck_velocity; })
      .Real("plant.friction.smoothing_velocity", positive, "tanh smoothing velocity [m/s]",
            [](C& c) -> double& { return c.plant.friction.smoothing_velocity; })
      .Integer(
          "gp.window_size", 2, 1000, "N latest points in the GP window",
          [](C& c, std::int64_t v) { c.gp.window_size = static_cast<int>(v); },
          [](const C& c) { return c.gp.window_size; })
      .Integer(
          "gp.min_points", 2, 1000, "points needed before the GP predicts (<= gp.window_size)",
          [](C& c, std::int64_t v) { c.gp.min_points = static_cast<int>(v); },
          [](const C& c) { return c.gp.min_points; })
      .Real("gp.kappa", unit, "prediction smoothing kappa (Sec. III-B)",
            [](C& c) -> double& { return c.gp.prediction_smoothing; })
      .Real("gp.epsilon", unit, "hyperparameter smoothing epsilon (Sec. III-B)",
            [](C& c) -> double& { return c.gp.hyperparameters.smoothing; })
      .Integer(
          "gp.gradient_steps", 0, 100, "log-likelihood gradient steps per tick (0 = fixed hyperparameters)",
          [](C& c, std::int64_t v) { c.gp.hyperparameters.gradient_steps = static_cast<int>(v); },
          [](const C& c) { return c.gp.hyperparameters.gradient_steps; })
      .Real("gp.step_size", positive, "log-space step per unit mean log-likelihood gradient",
            [](C& c) -> double& { return c.gp.hyperparameters.step_size; });
  const char* names[3] = {"noise_std", "signal_std", "length_scale"};
  const char* meanings[3] = {"sigma_y [N]", "sigma_f [N]", "lambda [input units]"};
  for (int i = 0; i < 3; ++i) {
    auto pick = [i](GpHyperparameters& h) -> double& {
      return i == 0 ? h.noise_std : i == 1 ? h.signal_std : h.length_scale;
    };
    s.Real(std::string("gp.initial.") + names[i], positive, std::string("initial ") + meanings[i],
           [pick](C& c) -> double& { return pick(c.gp.initial); })
        .Real(std::string("gp.lower.") + names[i], positive, std::string("lower bound of ") + meanings[i],
              [pick](C& c) -> double& { return pick(c.gp.hyperparameters.lower); })
        .Real(std::string("gp.upper.") + names[i], positive, std::string("upper bound of ") + meanings[i],
              [pick](C& c) -> double& { return pick(c.gp.hyperparameters.upper); });
  }
  s.Choice(
       "integrator.kind", "arkode, cvode_adams, cvode_bdf", "SUNDIALS method for the plant",
       [](C& c, const std::string& v) { c.integrator.kind = ParseIntegratorKind(v); },
       [](const C& c) { return IntegratorKindName(c.integrator.kind); })
      .Real("integrator.relative_tolerance", ConfigRange{0.0, 1.0, true, true}, "relative tolerance",
            [](C& c) -> double& { return c.integrator.relative_tolerance; })
      .Real("integrator.absolute_tolerance", positive, "absolute tolerance [state units]",
            [](C& c) -> double& { return c.integrator.absolute_tolerance; })
      .Boolean("log_csv", "write a CSV log per run into the output directory", [](C& c) -> bool& { return c.log_csv; })
      .CrossCheck(CheckPlanarCombination);
  return s;
}

}  // namespace

const ConfigSchema<PlanarConfig>& PlanarConfigSchema() {
  static const ConfigSchema<PlanarConfig> schema = MakePlanarConfigSchema();
  return schema;
}

}  // namespace idlearn
