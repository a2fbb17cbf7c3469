#include "blocks/framework/logged_simulation.h"

#include <limits>
#include <stdexcept>

#include "blocks/framework/tick_timing.h"

namespace idlearn {
namespace {

int LogRows(std::int64_t ticks) {
  if (ticks < 1 || ticks >= std::numeric_limits<int>::max()) {
    throw std::invalid_argument("LoggedSimulation: ticks must be >= 1 and < " +
                                std::to_string(std::numeric_limits<int>::max()) + ", got " + std::to_string(ticks));
  }
  return static_cast<int>(ticks) + 1;
}

}  // namespace

LoggedSimulation::LoggedSimulation(const Diagram& diagram, const SimulatorOptions& options, std::int64_t ticks)
    : ticks_(ticks), simulator_(diagram, options), log_(LogRows(ticks)) {
  simulator_.AddMonitor([this](const Context& context) { log_.Record(context); });
}

SampleSummary LoggedSimulation::Run() {
  simulator_.Initialize();
  return StepAndTime(simulator_, ticks_);
}

}  // namespace idlearn
