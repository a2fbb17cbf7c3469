#include "diagrams/run_status.h"

namespace idlearn {
namespace {

/// The divergence.* key that bounds the watched signal `label`.
std::string DivergenceKey(const std::string& label) {
  if (label == "q") return "divergence.max_abs_position";
  if (label == "qdot") return "divergence.max_abs_velocity";
  return "divergence.max_abs_torque";
}

}  // namespace

std::string RunStatus::name() const {
  switch (kind) {
    case Kind::kOk:
      return "ok";
    case Kind::kDiverged:
      return "diverged";
    case Kind::kFailed:
      return "failed";
  }
  return "failed";
}

bool RunStatus::ParseKind(const std::string& name, Kind& kind) {
  for (const Kind k : {Kind::kOk, Kind::kDiverged, Kind::kFailed}) {
    if (RunStatus{k, 0, 0.0, ""}.name() == name) {
      kind = k;
      return true;
    }
  }
  return false;
}

}  // namespace idlearn

namespace idlearn {

RunStatus RunStatusOf(const SimulationOutcome& outcome) {
  RunStatus status;
  if (outcome.violation) {
    const BoundViolation& v = *outcome.violation;
    status.kind = RunStatus::Kind::kDiverged;
    status.tick = v.tick;
    status.time_sec = v.time_sec;
    status.reason = v.Describe() + " (" + DivergenceKey(v.signal) + ")";
  } else if (outcome.failure) {
    status.kind = RunStatus::Kind::kFailed;
    status.tick = outcome.failure_tick;
    status.time_sec = outcome.failure_time_sec;
    status.reason = *outcome.failure;
  }
  return status;
}

}  // namespace idlearn
