#pragma once
/// @file
/// What one run of the planar study measured.

#include <array>
#include <cstdint>
#include <string>

#include "diagrams/planar/planar_config.h"
#include "diagrams/run_status.h"

namespace idlearn {

/// What one run measured.
struct PlanarRunResult {
  PlanarConfig config;
  RunStatus status;  ///< ok, or diverged/failed at a tick (the metrics then cover the ticks before it)
  double tracking_error_position = 0.0;  ///< mean over ticks and joints of |q_ref - q| [m] (true q)
  /// the same over each tenth of the ticks (tick k of K in tenth floor(10 k / K)); NaN for an empty tenth
  std::array<double, 10> tracking_error_position_by_decile{};
  double tracking_error_acceleration = 0.0;  ///< mean of |qdd_desired - qdd_actual| as measured [m/s^2]
  double mean_abs_offset = 0.0;              ///< mean |w| [N]
  double mean_abs_gp_feedforward = 0.0;      ///< mean |Psi| [N]
  double max_abs_position_error = 0.0;       ///< max |q_ref - q| [m]
  std::int64_t rejected_samples = 0;         ///< ticks whose non-finite measurement a learner refused (once each)
  std::int64_t gate_replaced_samples = 0;    ///< position samples the measurement gate replaced (once per tick)
  std::int64_t gate_relocks = 0;             ///< times the gate re-locked onto the measurement after a dropout
  std::int64_t untrusted_samples = 0;        ///< ticks the GP did not learn from (the gate did not vouch for them)
  std::int64_t jitter_recoveries = 0;        ///< GP fits that needed diagonal jitter
  std::int64_t accepted_hyperparameter_updates = 0;
  std::int64_t rejected_hyperparameter_updates = 0;
  bool gp_no_accepted_updates = false;  ///< GP+CONST: no hyperparameter update was accepted all run
  bool gp_inert = false;                ///< GP+CONST: mean |Psi| < kInertGpFeedforward
  std::int64_t ticks = 0;
  double wall_seconds = 0.0;    ///< wall time of the whole run (build, simulate, metrics)
  double tick_median_us = 0.0;  ///< median wall time of one Simulator::Step [us]
  double tick_p99_us = 0.0;
  double tick_max_us = 0.0;
  std::int64_t integrator_steps = 0;
};

}  // namespace idlearn
