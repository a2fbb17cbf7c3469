#include "diagrams/measured_positions.h"

namespace idlearn {

MeasuredPositions AddMeasuredPositions(DiagramBuilder& builder, OutputPort encoder, int num_joints,
                                       const SensorFaultInjector::Params& faults, const MeasurementGate::Params& gate,
                                       double period_sec) {
  MeasuredPositions measured{encoder, nullptr};
  if (faults.InjectsFaults()) {
    auto& injector = builder.Add<SensorFaultInjector>("sensor_faults", num_joints, faults, period_sec);
    builder.Connect(measured.q, injector.input("signal"));
    measured.q = injector.output("corrupted");
  }
  if (gate.enabled) {
    auto& measurement_gate = builder.Add<MeasurementGate>("measurement_gate", num_joints, gate, period_sec);
    builder.Connect(measured.q, measurement_gate.input("q"));
    measured.q = measurement_gate.output("q");
    measured.gate = &measurement_gate;
  }
  return measured;
}

}  // namespace idlearn
