#include "diagrams/divergence_watch.h"

namespace idlearn {

void WatchForDivergence(LoggedSimulation& simulation, const DivergenceBounds& bounds, OutputPort q, OutputPort qdot,
                        OutputPort tau, OutputPort w, OutputPort psi) {
  simulation.Watch(q, "q", bounds.max_abs_position);
  simulation.Watch(qdot, "qdot", bounds.max_abs_velocity);
  simulation.Watch(tau, "tau", bounds.max_abs_torque);
  if (w.block != nullptr) simulation.Watch(w, "w", bounds.max_abs_torque);
  if (psi.block != nullptr) simulation.Watch(psi, "psi", bounds.max_abs_torque);
}

}  // namespace idlearn
