#pragma once
/// @file
/// What the report tables of every scenario kind are made of: running means, number cells, and the
/// timing fields of a run record in summary.json.

#include <fmt/format.h>

#include <array>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "diagrams/controller_variant.h"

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

/// A table cell's mean over the runs of the cell that finished (status ok), and how many runs the cell has.
struct FinishedMean {
  RunningMean mean;
  int runs = 0;
  /// Counts a run of the cell; its value enters the mean only if it `finished`.
  void Add(double v, bool finished) {
    ++runs;
    if (finished) mean.Add(v);
  }
  double value() const { return mean.value(); }
};

/// `v` with `digits` decimals, or "-" for a value that is not finite (an empty cell).
inline std::string NumberCell(double v, int digits) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("-");
}

/// NumberCell() of the cell's mean, followed by " (k of n runs)" when some of its n runs did not finish.
inline std::string MeanCell(const FinishedMean& cell, int digits) {
  const std::string number = NumberCell(cell.value(), digits);
  return cell.mean.count == cell.runs ? number : fmt::format("{} ({} of {} runs)", number, cell.mean.count, cell.runs);
}

/// Adds the status of a run to its record: "status" ("ok", "diverged", "failed") and, when not ok,
/// "status_tick", "status_time_sec" and "status_reason".
template <class Result>
void AddRunStatus(nlohmann::ordered_json& run, const Result& r) {
  run["status"] = r.status.name();
  if (r.status.ok()) return;
  run["status_tick"] = r.status.tick;
  run["status_time_sec"] = r.status.time_sec;
  run["status_reason"] = r.status.reason;
}

/// Adds the flags of a GP+CONST run's record: "gp_no_accepted_updates", "gp_inert" (nothing for other
/// variants).
template <class Result>
void AddGpFlags(nlohmann::ordered_json& run, const Result& r) {
  if (r.config.variant != ControllerVariant::kGpConst) return;
  run["gp_no_accepted_updates"] = r.gp_no_accepted_updates;
  run["gp_inert"] = r.gp_inert;
}

/// The ten per-decile values as a JSON array (NaN as null).
template <std::size_t N>
nlohmann::ordered_json ArrayOf(const std::array<double, N>& values) {
  nlohmann::ordered_json array = nlohmann::ordered_json::array();
  for (double v : values) array.push_back(v);
  return array;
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
