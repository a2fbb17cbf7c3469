#include "diagrams/run_length_limits.h"

#include <cmath>
#include <sstream>

#include "diagrams/config_error.h"
#include "diagrams/config_values.h"

namespace idlearn {

std::int64_t CheckRunTicks(double duration_sec, double control_period_sec, std::int64_t min_ticks,
                           const std::string& source) {
  const double ticks = duration_sec / control_period_sec;
  if (!(ticks <= static_cast<double>(kMaxRunTicks) + 0.5)) {
    std::ostringstream message;
    message << source << ": keys 'duration_sec' (" << FormatConfigReal(duration_sec) << ") / 'control_period_sec' ("
            << FormatConfigReal(control_period_sec) << ") give " << ticks << " ticks, more than the limit of "
            << kMaxRunTicks << " ticks per run";
    throw ConfigError(message.str());
  }
  const std::int64_t rounded = std::llround(ticks);
  if (rounded < min_ticks) {
    const std::string periods = min_ticks == 1 ? "one control period" : std::to_string(min_ticks) + " control periods";
    throw ConfigError(source + ": key 'duration_sec' (" + FormatConfigReal(duration_sec) + ") must be at least " +
                      periods + " (control_period_sec = " + FormatConfigReal(control_period_sec) + ")");
  }
  return rounded;
}

void CheckCsvLogSize(bool log_csv, std::int64_t ticks, int values_per_row, const std::string& source) {
  if (!log_csv) return;
  const double bytes = static_cast<double>(ticks + 1) * values_per_row * kCsvLogBytesPerValue;
  if (bytes > static_cast<double>(kMaxCsvLogBytes)) {
    std::ostringstream message;
    message.precision(3);
    message << source << ": key 'log_csv': the CSV log of " << ticks << " ticks (" << values_per_row
            << " values a row) would take up to " << bytes / static_cast<double>(std::int64_t{1} << 30)
            << " GiB, more than the limit of " << (kMaxCsvLogBytes >> 30)
            << " GiB per run; set log_csv: false or shorten duration_sec";
    throw ConfigError(message.str());
  }
}

}  // namespace idlearn
