#include "diagrams/learning_rate_schedule_config_keys.h"

#include <stdexcept>

#include "diagrams/config_values.h"

namespace idlearn {

void CheckLearningRateScheduleKeys(const LearningRateScheduleSettings& settings, double period_sec,
                                   const std::string& source) {
  const LearningRateSchedule::Params& p = settings.params;
  if (!(p.min <= p.max)) {
    throw ConfigError(source + ": key 'learning_rate_schedule.min' (" + FormatConfigReal(p.min) +
                      ") must be <= learning_rate_schedule.max (" + FormatConfigReal(p.max) + ")");
  }
  if (p.initial != 0.0 && !(p.initial >= p.min && p.initial <= p.max)) {
    throw ConfigError(source + ": key 'learning_rate_schedule.initial' (" + FormatConfigReal(p.initial) +
                      ") must be 0 (= learning_rate_schedule.max) or in [learning_rate_schedule.min, "
                      "learning_rate_schedule.max] = [" +
                      FormatConfigReal(p.min) + ", " + FormatConfigReal(p.max) + "]");
  }
  if (!(p.slow_time_sec > p.fast_time_sec)) {
    throw ConfigError(source + ": key 'learning_rate_schedule.slow_time_sec' (" + FormatConfigReal(p.slow_time_sec) +
                      ") must be > learning_rate_schedule.fast_time_sec (" + FormatConfigReal(p.fast_time_sec) + ")");
  }
  try {
    LearningRateSchedule schedule(1, p, period_sec);
  } catch (const std::invalid_argument& e) {
    throw ConfigError(source + ": keys 'learning_rate_schedule.*' at control_period_sec " +
                      FormatConfigReal(period_sec) + ": " + e.what());
  }
}

}  // namespace idlearn
