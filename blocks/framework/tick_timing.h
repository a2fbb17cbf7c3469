#pragma once
/// @file
/// Wall-clock timing of a Simulator's control ticks.

#include <cstdint>
#include <functional>

#include "blocks/framework/simulator.h"
#include "solvers/log_spaced_histogram.h"

namespace idlearn {

/// Steps `simulator` (initialized) up to `ticks` times, timing each Step() with the steady clock into
/// `durations` [us], and stops early after a step at which `stop` (if given) returns true; returns the
/// steps done. The histogram's memory is fixed, so the timing neither grows with `ticks` nor allocates in
/// the ticks. An exception from Step() propagates, with the durations of the steps before it counted.
std::int64_t StepAndTime(Simulator& simulator, std::int64_t ticks, LogSpacedHistogram& durations,
                         const std::function<bool()>& stop = {});

}  // namespace idlearn
