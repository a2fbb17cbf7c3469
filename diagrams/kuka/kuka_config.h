#pragma once
/// @file
/// Every parameter of one run of the KUKA LWR 4+ study (the paper's Section IV-B, in simulation).

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "blocks/gaussian_process_error_model.h"
#include "blocks/measurement_gate.h"
#include "blocks/sensor_fault_injector.h"
#include "diagrams/controller_variant.h"
#include "diagrams/divergence_bounds.h"
#include "diagrams/kuka/kuka_disturbances.h"
#include "diagrams/kuka/kuka_model_dynamics.h"
#include "diagrams/learning_rate_schedule_config_keys.h"
#include "diagrams/motion_estimator_choice.h"
#include "diagrams/offset_step.h"
#include "solvers/ode_integrator.h"

namespace idlearn {

/// One run of the KUKA study (units in the field comments; keys and ranges in KukaConfigSchema()).
struct KukaConfig {
  KukaConfig() {
    gp.window_size = 50;
    gp.min_points = 50;
    gp.prediction_smoothing = 0.1;
    gp.hyperparameters.smoothing = 0.5;
    gp.hyperparameters.step_size = 1.0;
    // A noise floor of 0.05 N m, above the 0.01 N m torque noise: the targets tau - tau_model(qdd_a) also carry the
    // acceleration noise times M_hat (about 0.1 N m on the shoulder). With 0.01 a 120 s run that holds its last goal
    // for 100 s diverged at 109.6 s (the window of a resting arm is nearly one point, K nearly singular).
    gp.hyperparameters.lower.noise_std = 0.05;
    gp.initial = GpHyperparameters{1.0, 3.0, 3.0};
    // 1e-7: 5 Dormand-Prince steps per 1 ms tick instead of 8 on the friction-stiff arm, 7e-10 rad per tick and
    // 1e-9 rad over a 1 s open-loop replay against a 1e-12 reference (tests/bench/kuka_plant_bench.cpp).
    integrator.relative_tolerance = 1e-7;
    integrator.absolute_tolerance = 1e-7;
    // The scheduled eta spans the Tables II/III grid of rates (0.01, 0.05, 0.2).
    learning_rate_schedule.params.min = 0.01;
    learning_rate_schedule.params.max = 0.2;
  }
  double duration_sec = 20.0;         ///< simulated time
  double control_period_sec = 0.001;  ///< control tick (1 kHz, as the paper's KUKA loop)
  int policy = 1;                     ///< LQR policy sequence I..IV as 1..4
  ControllerVariant variant = ControllerVariant::kGpConst;
  double learning_rate = 0.05;    ///< eta of the offset adapter (dimensionless with the inertia-weighted step)
  double offset_smoothing = 1.0;  ///< beta of the applied offset's smoothing, (0, 1]
  OffsetStep offset_step = OffsetStep::kInertiaWeighted;
  /// learning_rate_schedule.*: a falling eta in place of learning_rate (off; min 0.01 and max 0.2)
  LearningRateScheduleSettings learning_rate_schedule;
  std::int64_t seed = 1;  ///< seeds all noise of the run (biases included)

  // Noise, as the paper's simulation: torque bias and noise on the command, magnitude-dependent
  // acceleration noise, optional encoder noise.
  KukaDisturbances disturbances;  ///< friction of the true arm, torque, acceleration and encoder noise

  // The true arm.
  double payload_mass_kg = 0.0;                                     ///< 0: no payload
  Eigen::Vector3d payload_com_m = Eigen::Vector3d(0.0, 0.0, 0.05);  ///< in the flange frame [m]
  double payload_attach_time_sec = 0.0;                             ///< when the payload is attached [s]

  /// The controller's rigid-body model (feedforward, offset step, GP target): a provided robot ("kuka_lwr4_fitted",
  /// the fitted baseline the provided scenarios use; "kuka_lwr4") or a URDF file of a 7-joint chain, e.g. the
  /// fitted_model.urdf of `idlearn fit-rbd`; empty = KukaLwr4Chain(). The true arm is always KukaLwr4Chain().
  std::string model_urdf;
  /// How the controller's model is computed (`model.dynamics`): the same rigid-body dynamics either way.
  ModelDynamics model_dynamics = ModelDynamics::kNewtonEuler;

  bool log_csv = false;  ///< stream the per-tick log to DIR/runNNNN_*.csv as the run goes

  GaussianProcessErrorModel::Params gp;  ///< window, kappa, epsilon, steps, bounds
  IntegratorSettings integrator;         ///< SUNDIALS method for the arm
  MotionEstimatorChoice estimator;       ///< estimator.*: qdot and qdd_actual (finite differences)
  MeasurementGate::Params gate;          ///< gate.*: the measurement gate in front of the controller (off)
  SensorFaultInjector::Params faults;    ///< faults.*: injected sensor faults on the measured positions (none)
  DivergenceBounds divergence;           ///< a run beyond these stops as diverged
};

}  // namespace idlearn
