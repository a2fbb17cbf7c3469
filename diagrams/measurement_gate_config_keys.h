#pragma once
/// @file
/// The configuration keys of the measurement gate ("gate.enabled", "gate.max_acceleration", ...) and of
/// the sensor fault injector ("faults.nan_probability", ...), for every scenario kind that measures
/// positions.

#include <cstdint>
#include <functional>
#include <string>

#include "blocks/measurement_gate.h"
#include "blocks/sensor_fault_injector.h"
#include "diagrams/config_schema.h"

namespace idlearn {

/// Checks the faults.* keys that involve each other (a spike probability needs a non-zero spike size);
/// throws ConfigError naming `source` and the keys.
void CheckSensorFaultKeys(const SensorFaultInjector::Params& faults, const std::string& source);

/// Declares the gate.* keys of `schema` on the parameters `gate` returns. gate.enabled is false by
/// default, so a scenario without the key runs as before.
template <class Config>
void AddMeasurementGateKeys(ConfigSchema<Config>& schema, std::function<MeasurementGate::Params&(Config&)> gate) {
  schema
      .Boolean("gate.enabled",
               "replace non-finite and impossible position samples by the extrapolation of the last good ones",
               [gate](Config& c) -> bool& { return gate(c).enabled; })
      .Real("gate.max_acceleration", ConfigRange::Positive(),
            "largest |joint acceleration| the gate accepts [m/s^2 or rad/s^2]: a sample further than "
            "a dt^2 j (j + 1) / 2 + 2 (j + 1) noise from the extrapolation is replaced",
            [gate](Config& c) -> double& { return gate(c).max_acceleration; })
      .Real("gate.noise_allowance", ConfigRange::NonNegative(),
            "largest measurement noise of one position sample the gate tolerates [m or rad] (e.g. 5 noise std)",
            [gate](Config& c) -> double& { return gate(c).noise_allowance; })
      .Integer(
          "gate.max_consecutive_replacements", 1, MeasurementGate::kMaxConsecutiveReplacements,
          "replacements in a row after which the gate holds its output and relocks on the next finite sample",
          [gate](Config& c, std::int64_t v) { gate(c).max_consecutive_replacements = static_cast<int>(v); },
          [gate](const Config& c) {
            Config copy = c;
            return gate(copy).max_consecutive_replacements;
          });
}

/// Declares the faults.* keys of `schema` on the parameters `faults` returns (random faults only; the
/// defaults inject none), and their cross-key check.
template <class Config>
void AddSensorFaultKeys(ConfigSchema<Config>& schema, std::function<SensorFaultInjector::Params&(Config&)> faults) {
  const ConfigRange probability{0.0, 1.0, false, false};
  schema
      .Real("faults.nan_probability", probability, "probability per tick that a position sample reads NaN",
            [faults](Config& c) -> double& { return faults(c).nan_probability; })
      .Real("faults.spike_probability", probability,
            "probability per tick that faults.spike_size is added to every entry of a position sample",
            [faults](Config& c) -> double& { return faults(c).spike_probability; })
      .Real("faults.spike_size", ConfigRange{}, "size of a random spike [m or rad]",
            [faults](Config& c) -> double& { return faults(c).spike_size; })
      .Real("faults.dropout_probability", probability,
            "probability per tick that a dropout of faults.dropout_ticks ticks starts",
            [faults](Config& c) -> double& { return faults(c).dropout_probability; })
      .Integer(
          "faults.dropout_ticks", 1, SensorFaultInjector::kMaxDropoutTicks, "length of a random dropout [ticks]",
          [faults](Config& c, std::int64_t v) { faults(c).dropout_ticks = static_cast<int>(v); },
          [faults](const Config& c) {
            Config copy = c;
            return faults(copy).dropout_ticks;
          })
      .Boolean("faults.dropout_holds", "a dropout repeats the last sample (frozen sensor) instead of reading NaN",
               [faults](Config& c) -> bool& { return faults(c).dropout_holds; })
      .CrossCheck([faults](const Config& c, const std::string& source) {
        Config copy = c;
        CheckSensorFaultKeys(faults(copy), source);
      });
}

}  // namespace idlearn
