#pragma once
/// @file
/// The paper's planar 2-D study (Section IV-A) as a diagram, and one run of it.

#include <cstdint>
#include <memory>
#include <string>

#include "blocks/finite_difference_estimator.h"
#include "blocks/gaussian_process_error_model.h"
#include "blocks/noise_injector.h"
#include "blocks/offset_adapter.h"
#include "blocks/sinusoidal_trajectory.h"
#include "diagrams/diagram.h"
#include "diagrams/scenario_config.h"
#include "plants/planar_point_mass_plant.h"

namespace idlearn {

/// What one run measured.
struct RunResult {
  ScenarioConfig config;
  double tracking_error_position = 0.0;      ///< mean over ticks and joints of |q_ref - q| [m] (true q)
  double tracking_error_acceleration = 0.0;  ///< mean of |qdd_desired - qdd_actual| as measured [m/s^2]
  double mean_abs_offset = 0.0;              ///< mean |w| [N]
  double mean_abs_gp_feedforward = 0.0;      ///< mean |Psi| [N]
  double max_abs_position_error = 0.0;       ///< max |q_ref - q| [m]
  std::int64_t rejected_samples = 0;         ///< non-finite measurements rejected by the learners
  std::int64_t jitter_recoveries = 0;        ///< GP fits that needed diagonal jitter
  std::int64_t accepted_hyperparameter_updates = 0;
  std::int64_t rejected_hyperparameter_updates = 0;
  std::int64_t ticks = 0;
  double wall_seconds = 0.0;    ///< wall time of the whole run (build, simulate, metrics)
  double tick_median_us = 0.0;  ///< median wall time of one Simulator::Step [us]
  double tick_p99_us = 0.0;
  double tick_max_us = 0.0;
  std::int64_t integrator_steps = 0;
  std::string csv_log;  ///< the per-tick log if config.log_csv
};

/// The planar diagram: figure-eight reference -> tracking policy -> rbd feedforward (M_hat = 2.5 I)
/// [+ offset adapter w] [+ GP error model Psi] -> torque sum -> point-mass plant with friction ->
/// position noise -> finite-difference estimator -> back to the policy and the learners.
class PlanarScenario {
 public:
  /// Builds the diagram for `config` (throws std::invalid_argument for invalid parameters).
  explicit PlanarScenario(const ScenarioConfig& config);

  const Diagram& diagram() const { return *diagram_; }
  /// Sets the consistent start: plant at (q_ref(0), qdot_ref(0)), difference history as if it had moved
  /// with qdd_ref(0), seed of the noise.
  void SetInitialConditions(Context& context) const;
  /// Simulates config.duration_sec and measures.
  RunResult Run() const;

  const PlanarPointMassPlant& plant() const { return *plant_; }
  const OffsetAdapter* offset_adapter() const { return offset_; }
  const GaussianProcessErrorModel* error_model() const { return gp_; }

 private:
  ScenarioConfig config_;
  std::unique_ptr<Diagram> diagram_;
  const SinusoidalTrajectory* trajectory_ = nullptr;
  const PlanarPointMassPlant* plant_ = nullptr;
  const FiniteDifferenceEstimator* estimator_ = nullptr;
  const OffsetAdapter* offset_ = nullptr;
  const GaussianProcessErrorModel* gp_ = nullptr;
  OutputPort torque_, desired_acceleration_, actual_acceleration_;
};

}  // namespace idlearn
