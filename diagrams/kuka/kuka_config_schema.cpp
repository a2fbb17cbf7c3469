#include "diagrams/kuka/kuka_config_schema.h"

#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>

#include "diagrams/divergence_config_keys.h"
#include "diagrams/gaussian_process_config_keys.h"
#include "diagrams/integrator_config_keys.h"
#include "diagrams/kuka/kuka_disturbance_keys.h"
#include "diagrams/kuka/kuka_policies.h"
#include "diagrams/learning_rate_schedule_config_keys.h"
#include "diagrams/measurement_gate_config_keys.h"
#include "diagrams/motion_estimator_config_keys.h"
#include "diagrams/run_length_limits.h"
#include "plants/provided_robots.h"

namespace idlearn {
namespace {

void CheckKukaCombination(const KukaConfig& c, const std::string& source) {
  const std::int64_t ticks = CheckRunTicks(c.duration_sec, c.control_period_sec, 2, source);
  // A row: time, q, qdot, goal, qdd_desired, qdd_measured, qdd_true, tau [, w] [, psi] of the 7 joints.
  const int logged_signals =
      7 + (c.variant != ControllerVariant::kNone ? 1 : 0) + (c.variant == ControllerVariant::kGpConst ? 1 : 0);
  CheckCsvLogSize(c.log_csv, ticks, 1 + kKukaJoints * logged_signals, source);
  if (!c.model_urdf.empty()) {
    try {
      const RigidBodyChain model = LoadRobotChain(c.model_urdf);
      if (model.num_joints() != kKukaJoints) {
        throw std::invalid_argument("'" + c.model_urdf + "' has " + std::to_string(model.num_joints()) +
                                    " moving joints, the KUKA LWR 4+ has " + std::to_string(kKukaJoints));
      }
    } catch (const std::invalid_argument& e) {
      throw ConfigError(source + ": key 'model.urdf': " + e.what());
    }
  }
}

ConfigSchema<KukaConfig> MakeKukaConfigSchema() {
  using C = KukaConfig;
  const ConfigRange positive = ConfigRange::Positive();
  const ConfigRange non_negative = ConfigRange::NonNegative();
  ConfigSchema<C> s;
  s.Real("duration_sec", positive, "simulated time [s]", [](C& c) -> double& { return c.duration_sec; })
      .Real("control_period_sec", ConfigRange{0.0, 0.1, true, false}, "control tick [s]",
            [](C& c) -> double& { return c.control_period_sec; })
      .Integer(
          "policy", 1, 4, "LQR policy sequence I..IV", [](C& c, std::int64_t v) { c.policy = static_cast<int>(v); },
          [](const C& c) { return static_cast<std::int64_t>(c.policy); })
      .Choice(
          "variant", "NONE, CONST, GP+CONST", "controller: rbd only, + offset w, + offset w and GP Psi",
          [](C& c, const std::string& v) { c.variant = ParseVariant(v); },
          [](const C& c) { return VariantName(c.variant); })
      .Real("learning_rate", non_negative, "offset learning rate eta (dimensionless with offset.step inertia_weighted)",
            [](C& c) -> double& { return c.learning_rate; })
      .Real("offset.smoothing", ConfigRange::UnitInterval(), "beta of w = (1-beta) w + beta w_raw (1 = none)",
            [](C& c) -> double& { return c.offset_smoothing; })
      .Choice(
          "offset.step", "paper, inertia_weighted",
          "offset step: eq. 8, or weighted by the model's M_hat(q) (stable on light links)",
          [](C& c, const std::string& v) { c.offset_step = ParseOffsetStep(v); },
          [](const C& c) { return OffsetStepName(c.offset_step); })
      .Integer(
          "seed", 0, std::numeric_limits<std::int32_t>::max(), "seed of all noise of the run (biases included)",
          [](C& c, std::int64_t v) { c.seed = v; }, [](const C& c) { return c.seed; });
  AddKukaDisturbanceKeys<C>(s, [](C& c) -> KukaDisturbances& { return c.disturbances; });
  s.Real("plant.payload.mass_kg", ConfigRange{0.0, 20.0}, "payload at the flange (0 = none) [kg]",
         [](C& c) -> double& { return c.payload_mass_kg; })
      .RealList("plant.payload.com_m", 3, ConfigRange{-1.0, 1.0}, "payload centre of mass in the flange frame [m]",
                [](C& c) -> Eigen::Ref<Eigen::VectorXd> { return c.payload_com_m; })
      .Real("plant.payload.attach_time_sec", non_negative, "time the payload is attached [s]",
            [](C& c) -> double& { return c.payload_attach_time_sec; })
      .Text("model.urdf",
            "the controller's rigid-body model: kuka_lwr4_fitted (the fitted baseline), kuka_lwr4 (the true arm's "
            "rigid body) or a URDF file of 7 joints (e.g. a fitted_model.urdf); '' = kuka_lwr4",
            [](C& c) -> std::string& { return c.model_urdf; })
      .Choice(
          "model.dynamics", "newton_euler, simbody",
          "how the controller's model computes its torques: recursive Newton-Euler (fast) or Simbody (the same "
          "dynamics to rounding)",
          [](C& c, const std::string& v) { c.model_dynamics = ParseModelDynamics(v); },
          [](const C& c) { return ModelDynamicsName(c.model_dynamics); });
  AddLearningRateScheduleKeys<C>(
      s, [](C& c) -> LearningRateScheduleSettings& { return c.learning_rate_schedule; },
      [](const C& c) { return c.control_period_sec; });
  AddGaussianProcessKeys<C>(
      s, [](C& c) -> GaussianProcessErrorModel::Params& { return c.gp; }, kKukaJoints);
  AddMotionEstimatorKeys<C>(
      s, [](C& c) -> MotionEstimatorChoice& { return c.estimator; }, [](const C& c) { return c.control_period_sec; });
  AddMeasurementGateKeys<C>(s, [](C& c) -> MeasurementGate::Params& { return c.gate; });
  AddSensorFaultKeys<C>(s, [](C& c) -> SensorFaultInjector::Params& { return c.faults; });
  AddIntegratorKeys<C>(s, [](C& c) -> IntegratorSettings& { return c.integrator; });
  AddDivergenceKeys<C>(s, [](C& c) -> DivergenceBounds& { return c.divergence; });
  s.Boolean("log_csv", "write a CSV log per run into the output directory", [](C& c) -> bool& { return c.log_csv; });
  s.CrossCheck(CheckKukaCombination);
  return s;
}

}  // namespace

const ConfigSchema<KukaConfig>& KukaConfigSchema() {
  static const ConfigSchema<KukaConfig> schema = MakeKukaConfigSchema();
  return schema;
}

}  // namespace idlearn
