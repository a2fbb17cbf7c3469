#include "diagrams/kuka/kuka_fit_config_schema.h"

#include <cstdint>
#include <limits>
#include <string>

#include "diagrams/integrator_config_keys.h"
#include "diagrams/kuka/kuka_disturbance_keys.h"

namespace idlearn {
namespace {

void CheckKukaFitCombination(const KukaFitConfig& c, const std::string& source) {
  const double ticks = c.duration_sec / c.control_period_sec;
  if (ticks > 1e7) throw ConfigError(source + ": duration_sec / control_period_sec must be <= 1e7 ticks");
  const double training = (1.0 - c.held_out_fraction) * (ticks - 2.0);
  if (training < 10.0) {
    throw ConfigError(source +
                      ": duration_sec, control_period_sec and fit.held_out_fraction leave fewer than 10 "
                      "training samples");
  }
}

ConfigSchema<KukaFitConfig> MakeKukaFitConfigSchema() {
  using C = KukaFitConfig;
  const ConfigRange positive = ConfigRange::Positive();
  const ConfigRange non_negative = ConfigRange::NonNegative();
  ConfigSchema<C> s;
  s.Real("duration_sec", positive, "excitation time [s]", [](C& c) -> double& { return c.duration_sec; })
      .Real("control_period_sec", ConfigRange{0.0, 0.1, true, false}, "control and sample tick [s]",
            [](C& c) -> double& { return c.control_period_sec; })
      .Integer(
          "excitation.harmonics", 1, 8, "sines per joint (frequencies f0 h (1 + 0.13 i), amplitudes ~ 1/h)",
          [](C& c, std::int64_t v) { c.harmonics = static_cast<int>(v); },
          [](const C& c) { return static_cast<std::int64_t>(c.harmonics); })
      .Real("excitation.base_frequency_hz", ConfigRange{0.0, 2.0, true, false}, "base frequency f0 [Hz]",
            [](C& c) -> double& { return c.base_frequency_hz; })
      .Real("excitation.amplitude_rad", ConfigRange{0.0, 1.5, true, false},
            "summed amplitude per joint, capped by the limits less the margin [rad]",
            [](C& c) -> double& { return c.amplitude_rad; })
      .Real("excitation.limit_margin_rad", ConfigRange{0.0, 1.0}, "distance of the reference from each limit [rad]",
            [](C& c) -> double& { return c.limit_margin_rad; })
      .Real("tracking.kp", ConfigRange{0.0, 1e4}, "tracking gain kp of qdd_d = qdd_ref + kp e + kd edot [1/s^2]",
            [](C& c) -> double& { return c.kp; })
      .Real("tracking.kd", ConfigRange{0.0, 1e3}, "tracking gain kd [1/s]", [](C& c) -> double& { return c.kd; })
      .Integer(
          "seed", 0, std::numeric_limits<std::int32_t>::max(), "seed of all noise of the run (biases included)",
          [](C& c, std::int64_t v) { c.seed = v; }, [](const C& c) { return c.seed; });
  AddKukaDisturbanceKeys<C>(s, [](C& c) -> KukaDisturbances& { return c.disturbances; });
  s.Real("model.mass_scale", ConfigRange{0.1, 10.0},
         "the fit's starting model: KukaLwr4Chain with every link mass and inertia times this",
         [](C& c) -> double& { return c.model_mass_scale; })
      .Real("fit.prior_weight", non_negative, "weight of the prior towards the starting model [(N m)^2]",
            [](C& c) -> double& { return c.prior_weight; })
      .Integer(
          "fit.max_iterations", 1, 100000, "Levenberg-Marquardt iterations per continuation stage",
          [](C& c, std::int64_t v) { c.max_iterations = static_cast<int>(v); },
          [](const C& c) { return static_cast<std::int64_t>(c.max_iterations); })
      .Real("fit.held_out_fraction", ConfigRange{0.0, 1.0, false, true},
            "last fraction of the samples held out of the fit, to measure prediction error",
            [](C& c) -> double& { return c.held_out_fraction; });
  AddIntegratorKeys<C>(s, [](C& c) -> IntegratorSettings& { return c.integrator; });
  s.CrossCheck(CheckKukaFitCombination);
  return s;
}

}  // namespace

const ConfigSchema<KukaFitConfig>& KukaFitConfigSchema() {
  static const ConfigSchema<KukaFitConfig> schema = MakeKukaFitConfigSchema();
  return schema;
}

}  // namespace idlearn
