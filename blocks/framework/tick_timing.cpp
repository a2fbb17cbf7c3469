#include "blocks/framework/tick_timing.h"

#include <chrono>
#include <vector>

namespace idlearn {

SampleSummary StepAndTime(Simulator& simulator, std::int64_t ticks) {
  std::vector<double> tick_us(static_cast<std::size_t>(ticks > 0 ? ticks : 0));
  for (std::int64_t k = 0; k < ticks; ++k) {
    const auto start = std::chrono::steady_clock::now();
    simulator.Step();
    tick_us[static_cast<std::size_t>(k)] =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start).count();
  }
  return SummarizeSamples(tick_us);
}

}  // namespace idlearn
