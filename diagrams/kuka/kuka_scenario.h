#pragma once
/// @file
/// The paper's KUKA LWR 4+ study (Section IV-B) in simulation as a diagram, and one run of it.

#include <iosfwd>
#include <memory>

#include "blocks/finite_difference_estimator.h"
#include "blocks/framework/diagram.h"
#include "blocks/gaussian_process_error_model.h"
#include "blocks/joint_limit_monitor.h"
#include "blocks/lqr_policy_sequencer.h"
#include "blocks/measurement_gate.h"
#include "blocks/motion_estimator.h"
#include "blocks/offset_adapter.h"
#include "diagrams/kuka/kuka_config.h"
#include "diagrams/kuka/kuka_run_result.h"
#include "plants/chain_plant.h"

namespace idlearn {

/// The KUKA diagram, one control tick (Algorithm 1 on all 7 joints):
///   LQR policy sequencer (q_m, qdot_m) -> qdd_d -> rigid-body feedforward (the arm's rigid-body model)
///   [+ offset adapter w] [+ GP error model Psi] -> torque sum -> torque bias + noise -> true arm (friction,
///   optional payload) -> encoder noise -> finite differences -> acceleration noise (std a + b |qdd|) ->
///   the learners; a joint-limit monitor and noise-free differences of the true positions for evaluation.
class KukaScenario {
 public:
  /// Builds the diagram for `config` (throws std::invalid_argument for invalid parameters).
  explicit KukaScenario(const KukaConfig& config);

  const Diagram& diagram() const { return *diagram_; }
  /// Plant at rest at the home posture, difference histories at rest, the noise seed.
  void SetInitialConditions(Context& context) const;
  /// Simulates config.duration_sec and measures (metrics accumulated tick by tick: the memory does not grow
  /// with the duration). Writes the per-tick CSV log (time, q, qdot, goal, qdd_desired, qdd_measured,
  /// qdd_true, tau[, w][, psi]; rows 0..ticks) to `csv_log` as the run goes if it is not null.
  KukaRunResult Run(std::ostream* csv_log = nullptr) const;

 private:
  KukaConfig config_;
  std::unique_ptr<Diagram> diagram_;
  const ChainPlant* plant_ = nullptr;
  const LqrPolicySequencer* sequencer_ = nullptr;
  const MotionEstimator* estimator_ = nullptr;
  const FiniteDifferenceEstimator* true_estimator_ = nullptr;
  const JointLimitMonitor* limits_ = nullptr;
  const OffsetAdapter* offset_ = nullptr;
  const GaussianProcessErrorModel* gp_ = nullptr;
  const MeasurementGate* gate_ = nullptr;
  OutputPort torque_, desired_acceleration_, measured_acceleration_, true_acceleration_, goal_;
};

}  // namespace idlearn
