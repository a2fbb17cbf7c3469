#include "diagrams/planar/planar_config_schema.h"

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "diagrams/divergence_config_keys.h"
#include "diagrams/gaussian_process_config_keys.h"
#include "diagrams/integrator_config_keys.h"
#include "diagrams/learning_rate_schedule_config_keys.h"
#include "diagrams/measurement_gate_config_keys.h"
#include "diagrams/motion_estimator_config_keys.h"
#include "diagrams/run_length_limits.h"

namespace idlearn {
namespace {

void CheckPlanarCombination(const PlanarConfig& c, const std::string& source) {
  if (c.plant.friction.static_friction < c.plant.friction.coulomb) {
    throw ConfigError(source + ": key 'plant.friction.static' must be >= plant.friction.coulomb");
  }
  const std::int64_t ticks = CheckRunTicks(c.duration_sec, c.control_period_sec, 1, source);
  // A row: time, q_ref, q, qdot, qdd_desired, qdd_actual, tau [, w] [, psi] of the two joints.
  const int logged_signals =
      6 + (c.variant != ControllerVariant::kNone ? 1 : 0) + (c.variant == ControllerVariant::kGpConst ? 1 : 0);
  CheckCsvLogSize(c.log_csv, ticks, 1 + 2 * logged_signals, source);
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
            [](C& c) -> double& { return c.plant.friction.smoothing_velocity; });
  AddLearningRateScheduleKeys<C>(
      s, [](C& c) -> LearningRateScheduleSettings& { return c.learning_rate_schedule; },
      [](const C& c) { return c.control_period_sec; });
  AddGaussianProcessKeys<C>(
      s, [](C& c) -> GaussianProcessErrorModel::Params& { return c.gp; }, 2);  // the x and y axes
  AddMotionEstimatorKeys<C>(
      s, [](C& c) -> MotionEstimatorChoice& { return c.estimator; }, [](const C& c) { return c.control_period_sec; });
  AddMeasurementGateKeys<C>(s, [](C& c) -> MeasurementGate::Params& { return c.gate; });
  AddSensorFaultKeys<C>(s, [](C& c) -> SensorFaultInjector::Params& { return c.faults; });
  AddIntegratorKeys<C>(s, [](C& c) -> IntegratorSettings& { return c.integrator; });
  AddDivergenceKeys<C>(s, [](C& c) -> DivergenceBounds& { return c.divergence; });
  s.Boolean("log_csv", "write a CSV log per run into the output directory", [](C& c) -> bool& {
     return c.log_csv;
   }).CrossCheck(CheckPlanarCombination);
  return s;
}

}  // namespace

const ConfigSchema<PlanarConfig>& PlanarConfigSchema() {
  static const ConfigSchema<PlanarConfig> schema = MakePlanarConfigSchema();
  return schema;
}

}  // namespace idlearn
