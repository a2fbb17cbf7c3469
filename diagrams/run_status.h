#pragma once
/// @file
/// How a run ended: it finished, it diverged (stopped at a tick) or it failed (a tick threw).

#include <cstdint>
#include <string>

#include "blocks/framework/logged_simulation.h"

namespace idlearn {

/// The status of a run. "ok": every tick ran. "diverged": stopped at `tick` because a watched signal was
/// not finite or beyond its bound (DivergenceBounds); `reason` names the signal, joint, value and bound.
/// "failed": an exception ended the run at `tick` (e.g. the integrator gave up); `reason` is its message.
struct RunStatus {
  enum class Kind { kOk, kDiverged, kFailed };
  Kind kind = Kind::kOk;
  std::int64_t tick = 0;  ///< tick at which a run that is not ok stopped
  double time_sec = 0.0;  ///< its time [s]
  std::string reason;     ///< why it stopped (empty when ok)

  bool ok() const { return kind == Kind::kOk; }
  /// "ok", "diverged" or "failed".
  std::string name() const;
  /// The kind named `name`; false if it is none of the three.
  static bool ParseKind(const std::string& name, Kind& kind);
};

/// A GP+CONST run whose mean |Psi| over the run is below this [N or N m] is flagged gp_inert: its GP
/// contributed nothing (e.g. a length scale so small that every prediction is the prior mean 0).
constexpr double kInertGpFeedforward = 1e-9;

/// The status of a run that ended with `outcome`: ok if it finished; diverged with the watched signal, joint,
/// value, bound and its key (divergence.max_abs_position for "q", max_abs_velocity for "qdot",
/// max_abs_torque for the others); failed with the exception's message.
RunStatus RunStatusOf(const SimulationOutcome& outcome);

}  // namespace idlearn
