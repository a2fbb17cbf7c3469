#pragma once
/// @file
/// The paper's planar 2-D study (Section IV-A) as a diagram, and one run of it.

#include <cstdint>
#include <iosfwd>
#include <memory>
#include <string>

#include "blocks/framework/diagram.h"
#include "blocks/gaussian_process_error_model.h"
#include "blocks/measurement_gate.h"
#include "blocks/motion_estimator.h"
#include "blocks/noise_injector.h"
#include "blocks/offset_adapter.h"
#include "blocks/sinusoidal_trajectory.h"
#include "diagrams/planar/planar_config.h"
#include "diagrams/planar/planar_run_result.h"
#include "plants/planar_point_mass_plant.h"

namespace idlearn {

/// The planar diagram: figure-eight reference -> tracking policy -> rbd feedforward (M_hat = 2.5 I)
/// [+ offset adapter w] [+ GP error model Psi] -> torque sum -> point-mass plant with friction ->
/// position noise -> finite-difference estimator -> back to the policy and the learners.
class PlanarScenario {
 public:
  /// Builds the diagram for `config` (throws std::invalid_argument for invalid parameters).
  explicit PlanarScenario(const PlanarConfig& config);

  const Diagram& diagram() const { return *diagram_; }
  /// Sets the consistent start: plant at (q_ref(0), qdot_ref(0)), difference history as if it had moved
  /// with qdd_ref(0), seed of the noise.
  void SetInitialConditions(Context& context) const;
  /// Simulates config.duration_sec and measures (metrics accumulated tick by tick: the memory does not grow
  /// with the duration). Writes the per-tick CSV log (time, q_ref, q, qdot, qdd_desired, qdd_actual, tau[, w]
  /// [, psi]; rows 0..ticks) to `csv_log` as the run goes if it is not null.
  PlanarRunResult Run(std::ostream* csv_log = nullptr) const;

  const PlanarPointMassPlant& plant() const { return *plant_; }
  const OffsetAdapter* offset_adapter() const { return offset_; }
  const GaussianProcessErrorModel* error_model() const { return gp_; }

 private:
  PlanarConfig config_;
  std::unique_ptr<Diagram> diagram_;
  const SinusoidalTrajectory* trajectory_ = nullptr;
  const PlanarPointMassPlant* plant_ = nullptr;
  const MotionEstimator* estimator_ = nullptr;
  const OffsetAdapter* offset_ = nullptr;
  const GaussianProcessErrorModel* gp_ = nullptr;
  const MeasurementGate* gate_ = nullptr;
  OutputPort torque_, desired_acceleration_, actual_acceleration_;
};

}  // namespace idlearn
