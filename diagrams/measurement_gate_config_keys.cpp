#include "diagrams/measurement_gate_config_keys.h"

namespace idlearn {

void CheckSensorFaultKeys(const SensorFaultInjector::Params& faults, const std::string& source) {
  if (faults.spike_probability > 0.0 && faults.spike_size == 0.0) {
    throw ConfigError(source + ": key 'faults.spike_size' must not be 0 when faults.spike_probability (" +
                      FormatConfigReal(faults.spike_probability) + ") is > 0");
  }
}

}  // namespace idlearn
