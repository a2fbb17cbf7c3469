#include "blocks/framework/tick_timing.h"

#include <chrono>

namespace idlearn {

std::int64_t StepAndTime(Simulator& simulator, std::int64_t ticks, LogSpacedHistogram& durations,
                         const std::function<bool()>& stop) {
  std::int64_t steps = 0;
  while (steps < ticks) {
    const auto start = std::chrono::steady_clock::now();
    simulator.Step();
    durations.Add(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count());
    ++steps;
    if (stop && stop()) break;
  }
  return steps;
}

}  // namespace idlearn
