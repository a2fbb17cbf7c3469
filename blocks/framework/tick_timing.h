#pragma once
/// @file
/// Wall-clock timing of a Simulator's control ticks.

#include <cstdint>

#include "blocks/framework/simulator.h"
#include "solvers/percentiles.h"

namespace idlearn {

/// Steps `simulator` (initialized) `ticks` times, timing each Step() with the steady clock, and returns the
/// median, tail percentiles and maximum of the tick durations [us]. The sample buffer is allocated before
/// the first tick, so the timing adds no allocation to the ticks.
SampleSummary StepAndTime(Simulator& simulator, std::int64_t ticks);

}  // namespace idlearn
