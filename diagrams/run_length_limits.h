#pragma once
/// @file
/// The limits on a run's length and on its CSV log, checked when a scenario file is loaded.

#include <cstdint>
#include <string>

namespace idlearn {

/// Most control ticks a run may have (duration_sec / control_period_sec): 1e8, e.g. 11.6 days at 100 Hz or
/// 27.8 hours at 1 kHz. A run's memory does not grow with its length (its metrics are accumulated online
/// and its CSV log is streamed to disk), so the limit bounds its run time.
constexpr std::int64_t kMaxRunTicks = 100000000;
/// Largest CSV log one run may write (log_csv: true): 1 GiB, estimated at kCsvLogBytesPerValue bytes per
/// logged value (ticks + 1 rows).
constexpr std::int64_t kMaxCsvLogBytes = std::int64_t{1} << 30;
/// Upper bound on the text of one logged value: 10 significant digits, sign, exponent and comma.
constexpr int kCsvLogBytesPerValue = 18;

/// The number of control ticks of a run, round(duration_sec / control_period_sec). Throws ConfigError naming
/// `source`, duration_sec, control_period_sec and the limit unless min_ticks <= ticks <= kMaxRunTicks.
std::int64_t CheckRunTicks(double duration_sec, double control_period_sec, std::int64_t min_ticks,
                           const std::string& source);
/// With `log_csv`, throws ConfigError naming `source`, log_csv, the estimated size and kMaxCsvLogBytes if the
/// log of `ticks` + 1 rows of `values_per_row` values (the time included) would exceed kMaxCsvLogBytes.
void CheckCsvLogSize(bool log_csv, std::int64_t ticks, int values_per_row, const std::string& source);

}  // namespace idlearn
