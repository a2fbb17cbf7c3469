#pragma once
/// @file
/// Puts a scenario's plant state, torque and learned terms under the divergence bounds.

#include "blocks/framework/logged_simulation.h"
#include "blocks/framework/port.h"
#include "diagrams/divergence_bounds.h"

namespace idlearn {

/// Watches, in `simulation`, the positions `q` ("q", bound max_abs_position), the velocities `qdot` ("qdot",
/// max_abs_velocity), the commanded torque `tau` ("tau", max_abs_torque) and, when their ports are not
/// null (the variant has them), the offset `w` ("w") and the GP feedforward `psi` ("psi"), both also
/// under max_abs_torque. The labels are the ones RunStatusOf() maps back to their keys.
void WatchForDivergence(LoggedSimulation& simulation, const DivergenceBounds& bounds, OutputPort q, OutputPort qdot,
                        OutputPort tau, OutputPort w, OutputPort psi);

}  // namespace idlearn
