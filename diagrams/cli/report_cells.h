#pragma once
/// @file
/// What the report tables of every scenario kind are made of: running means, number cells, and the
/// timing fields of a run record in summary.json.

#include <fmt/format.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

namespace idlearn {

/// The mean of the values added so far (NaN before the first).
struct RunningMean {
  double sum = 0.0;
  int count = 0;
  void Add(double v) {
    sum += v;
    ++count;
  }
  double value() const { return count ? sum / count : std::nan(""); }
};

/// `v` with `digits` decimals, or "-" for a value that is not finite (an empty cell).
inline std::string NumberCell(double v, int digits) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("-");
}

/// Adds the counters and timings every run result has (ticks, tick_median_us, tick_p99_us, tick_max_us,
/// wall_seconds) to a run record.
template <class Result>
void AddRunTiming(nlohmann::ordered_json& run, const Result& r) {
  run["ticks"] = r.ticks;
  run["tick_median_us"] = r.tick_median_us;
  run["tick_p99_us"] = r.tick_p99_us;
  run["tick_max_us"] = r.tick_max_us;
  run["wall_seconds"] = r.wall_seconds;
}

}  // namespace idlearn
