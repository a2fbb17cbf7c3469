#pragma once
/// @file
/// Every parameter of one run of the planar 2-D study.

#include <cstdint>

#include "blocks/gaussian_process_error_model.h"
#include "blocks/measurement_gate.h"
#include "blocks/sensor_fault_injector.h"
#include "diagrams/controller_variant.h"
#include "diagrams/divergence_bounds.h"
#include "diagrams/learning_rate_schedule_config_keys.h"
#include "diagrams/motion_estimator_choice.h"
#include "plants/planar_point_mass_plant.h"
#include "solvers/ode_integrator.h"

namespace idlearn {

/// One run of the planar study (units in the field comments; the keys and ranges users set them by are
/// in PlanarConfigSchema()).
struct PlanarConfig {
  /// The planar study's defaults (diagrams/scenarios/planar_table1.yaml spells them out).
  PlanarConfig() {
    gp.hyperparameters.smoothing = 0.5;
    gp.hyperparameters.step_size = 1.0;
    gp.hyperparameters.lower.noise_std = 1e-2;  // 0.01 N floor keeps K well conditioned on noise-free data
    gp.initial = GpHyperparameters{10.0, 3.0, 1.0};
  }
  double duration_sec = 5.0;         ///< simulated time
  double control_period_sec = 0.01;  ///< control tick (100 Hz in the paper's planar study)
  ControllerVariant variant = ControllerVariant::kGpConst;
  double learning_rate = 0.5;     ///< eta of the offset adapter [N per m/s^2]
  double offset_smoothing = 1.0;  ///< beta of the applied offset's exponential smoothing, (0, 1]
  /// learning_rate_schedule.*: a falling eta in place of learning_rate (off; min 0.1 and max 0.9, Table I's grid)
  LearningRateScheduleSettings learning_rate_schedule;
  double noise_std = 1e-4;               ///< std of the Gaussian noise on measured positions [m]
  std::int64_t seed = 1;                 ///< seeds all noise of the run
  double policy_kp = 0.0;                ///< tracking policy position gain [1/s^2]
  double policy_kd = 0.0;                ///< tracking policy velocity gain [1/s]
  double model_mass_kg = 2.5;            ///< M_hat = model_mass I (eq. 13)
  PlanarPointMassPlant::Params plant;    ///< true M = 5 I plus unmodelled friction (eq. 12)
  GaussianProcessErrorModel::Params gp;  ///< window, kappa, epsilon, steps, bounds
  IntegratorSettings integrator;         ///< SUNDIALS method for the plant
  MotionEstimatorChoice estimator;       ///< estimator.*: qdot and qdd_actual (finite differences)
  MeasurementGate::Params gate;          ///< gate.*: the measurement gate in front of the controller (off)
  SensorFaultInjector::Params faults;    ///< faults.*: injected sensor faults on the measured positions (none)
  DivergenceBounds divergence;           ///< a run beyond these stops as diverged
  bool log_csv = false;                  ///< stream the per-tick log to DIR/runNNNN_*.csv as the run goes
};

}  // namespace idlearn
