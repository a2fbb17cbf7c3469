#pragma once
/// @file
/// What one run of the KUKA study measured.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

#include "diagrams/kuka/kuka_config.h"
#include "diagrams/run_status.h"

namespace idlearn {

/// Metrics of one run (means over the control ticks and the 7 joints unless said otherwise).
struct KukaRunResult {
  KukaConfig config;
  RunStatus status;  ///< ok, or diverged/failed at a tick (the metrics then cover the ticks before it)
  /// mean |qdd_d - qdd_a| with qdd_a the true acceleration (second differences of the noise-free
  /// positions) [rad/s^2]: Table II's quantity, free of the measurement noise.
  double tracking_error_acceleration = 0.0;
  /// the same with the measured (noisy) acceleration the learners see [rad/s^2].
  double tracking_error_acceleration_measured = 0.0;
  Eigen::VectorXd tracking_error_acceleration_per_joint;  ///< the same per joint [rad/s^2]
  double tracking_error_position = 0.0;                   ///< mean |q - goal| [rad] (how far from the current goal)
  /// the same over each tenth of the ticks (tick k of K in tenth floor(10 k / K)); NaN for an empty tenth
  std::array<double, 10> tracking_error_position_by_decile{};
  double mean_abs_offset = 0.0;                       ///< mean |w| [N m]: Table III's quantity
  Eigen::VectorXd mean_abs_offset_per_joint;          ///< mean |w| per joint [N m] (empty without an offset)
  double mean_abs_gp_feedforward = 0.0;               ///< mean |Psi| [N m]
  Eigen::VectorXd mean_abs_gp_feedforward_per_joint;  ///< mean |Psi| per joint [N m] (empty without the GP)
  double max_abs_torque = 0.0;                        ///< max |tau| commanded [N m]
  std::int64_t policy_switches = 0;                   ///< goal changes of the LQR sequencer
  std::int64_t timeouts = 0;                          ///< goal changes by timeout
  std::int64_t joint_limit_violations = 0;            ///< ticks with a joint outside its position limits
  std::int64_t rejected_samples = 0;       ///< ticks whose non-finite measurement a learner refused (once each)
  std::int64_t gate_replaced_samples = 0;  ///< position samples the measurement gate replaced (once per tick)
  std::int64_t gate_relocks = 0;           ///< times the gate re-locked onto the measurement after a dropout
  std::int64_t untrusted_samples = 0;      ///< ticks the GP did not learn from (the gate did not vouch for them)
  std::int64_t accepted_hyperparameter_updates = 0;
  std::int64_t rejected_hyperparameter_updates = 0;
  bool gp_no_accepted_updates = false;  ///< GP+CONST: no hyperparameter update was accepted all run
  bool gp_inert = false;                ///< GP+CONST: mean |Psi| < kInertGpFeedforward
  std::int64_t ticks = 0;
  double wall_seconds = 0.0;      ///< wall time of the run
  double real_time_factor = 0.0;  ///< simulated seconds per wall second
  double tick_median_us = 0.0;    ///< median wall time of one Simulator::Step [us]
  double tick_p99_us = 0.0;
  double tick_max_us = 0.0;
};

}  // namespace idlearn
