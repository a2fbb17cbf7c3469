#pragma once
/// @file
/// The configuration keys of the falling learning rate ("learning_rate_schedule.enabled", ...), for every
/// scenario kind with an offset adapter.

#include <functional>
#include <string>

#include "blocks/learning_rate_schedule.h"
#include "diagrams/config_error.h"
#include "diagrams/config_schema.h"

namespace idlearn {

/// Whether the offset adapter's eta is scheduled, and the schedule's rule (docs/learning_rate_schedule.md).
struct LearningRateScheduleSettings {
  /// Off: the adapter steps with the constant learning_rate (the paper's method).
  bool enabled = false;
  /// The rule's constants; with the GP (GP+CONST) the schedule also reads its predictive variance ratio.
  LearningRateSchedule::Params params;
};

/// Checks the learning_rate_schedule.* keys that involve each other (min <= max, slow_time_sec >
/// fast_time_sec) and that the schedule can be built at `period_sec`; throws ConfigError naming `source`, the
/// keys and their values. Checked whether the schedule is enabled or not, so a sweep that turns it on
/// cannot fail in a run.
void CheckLearningRateScheduleKeys(const LearningRateScheduleSettings& settings, double period_sec,
                                   const std::string& source);

/// Declares the learning_rate_schedule.* keys of `schema` on the settings `schedule` returns, and their
/// cross-key check at the control period `period_sec` returns. learning_rate_schedule.enabled is false by
/// default, so a scenario without the keys runs as before.
template <class Config>
void AddLearningRateScheduleKeys(ConfigSchema<Config>& schema,
                                 std::function<LearningRateScheduleSettings&(Config&)> schedule,
                                 std::function<double(const Config&)> period_sec) {
  const ConfigRange positive = ConfigRange::Positive();
  schema
      .Boolean("learning_rate_schedule.enabled",
               "schedule the offset's eta between learning_rate_schedule.min and .max instead of the constant "
               "learning_rate (docs/learning_rate_schedule.md)",
               [schedule](Config& c) -> bool& { return schedule(c).enabled; })
      .Real("learning_rate_schedule.min", positive, "lowest scheduled eta (units of learning_rate), <= .max",
            [schedule](Config& c) -> double& { return schedule(c).params.min; })
      .Real("learning_rate_schedule.max", positive, "highest scheduled eta (and by default the starting one), >= .min",
            [schedule](Config& c) -> double& { return schedule(c).params.max; })
      .Real("learning_rate_schedule.initial", ConfigRange::NonNegative(),
            "starting eta, in [.min, .max]; 0 = .max (a run that starts with no learned model)",
            [schedule](Config& c) -> double& { return schedule(c).params.initial; })
      .Real("learning_rate_schedule.fall_time_sec", positive,
            "time constant of eta's geometric fall toward .min while the model looks accurate [s]",
            [schedule](Config& c) -> double& { return schedule(c).params.fall_time_sec; })
      .Real("learning_rate_schedule.fast_time_sec", positive,
            "time constant of the fast average of the squared acceleration error [s], < .slow_time_sec",
            [schedule](Config& c) -> double& { return schedule(c).params.fast_time_sec; })
      .Real("learning_rate_schedule.slow_time_sec", positive,
            "time constant of the slow average of the squared acceleration error [s], > .fast_time_sec",
            [schedule](Config& c) -> double& { return schedule(c).params.slow_time_sec; })
      .Real("learning_rate_schedule.rise_ratio", ConfigRange{1.0, ConfigRange::kInfinity, false, false},
            "fast / slow average above which eta jumps back to .max (a sudden change)",
            [schedule](Config& c) -> double& { return schedule(c).params.rise_ratio; })
      .Real("learning_rate_schedule.variance_threshold", ConfigRange::UnitInterval(),
            "GP+CONST: predictive variance / prior variance above which eta does not fall, and whose "
            "crossing upward makes it jump back to .max (1 = the variance is ignored)",
            [schedule](Config& c) -> double& { return schedule(c).params.variance_threshold; })
      .CrossCheck([schedule, period_sec](const Config& c, const std::string& source) {
        Config copy = c;
        CheckLearningRateScheduleKeys(schedule(copy), period_sec(c), source);
      });
}

}  // namespace idlearn
