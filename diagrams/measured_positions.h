#pragma once
/// @file
/// The measured joint positions a scenario's controller reads: the encoder signal, optionally through
/// injected sensor faults and the measurement gate (docs/measurement_gate.md).

#include "blocks/framework/diagram_builder.h"
#include "blocks/measurement_gate.h"
#include "blocks/sensor_fault_injector.h"

namespace idlearn {

/// The port the controller reads its positions from, and the gate in front of it (null when off).
struct MeasuredPositions {
  OutputPort q;
  MeasurementGate* gate = nullptr;
};

/// Adds to `builder`, behind `encoder` (`num_joints` positions [rad or m] every `period_sec` [s]), a
/// SensorFaultInjector "sensor_faults" when `faults` injects any, then a MeasurementGate
/// "measurement_gate" when `gate.enabled`, and returns the last port of that chain. Call it after the
/// scenario's other blocks are added, so that no other block's noise stream changes with these keys.
/// Throws std::invalid_argument as the two blocks' constructors do.
MeasuredPositions AddMeasuredPositions(DiagramBuilder& builder, OutputPort encoder, int num_joints,
                                       const SensorFaultInjector::Params& faults, const MeasurementGate::Params& gate,
                                       double period_sec);

}  // namespace idlearn
