#pragma once
/// @file
/// What `idlearn run` and `idlearn merge` say about the runs of a sweep that did not finish (diverged or
/// failed): a section of table.md, a line on the console, and the exit code.

#include <fmt/format.h>

#include <cstddef>
#include <string>
#include <vector>

#include "diagrams/cli/scenario_file.h"
#include "diagrams/cli/sweep_results.h"
#include "diagrams/config_schema.h"
#include "diagrams/run_status.h"

namespace idlearn {

/// Exit code of `idlearn run` and `idlearn merge` when every output was written but at least one run did
/// not finish (status "diverged" or "failed"); 0 means every run is ok, 2 is kept for bad input.
constexpr int kExitRunsDidNotFinish = 3;

/// "learning_rate=100, seed=2": the swept keys' values of `config` (empty for a single run).
template <class Config>
std::string SweptValues(const ConfigSchema<Config>& schema, const std::vector<SweepAxis>& axes, const Config& config) {
  std::string text;
  for (const auto& [key, value] : schema.Flatten(config)) {
    for (const SweepAxis& axis : axes) {
      if (axis.key == key) text += (text.empty() ? "" : ", ") + key + "=" + value;
    }
  }
  return text;
}

/// Number of runs in `results` whose status is not ok.
template <class Result>
std::size_t UnfinishedRuns(const SweepResults<Result>& results) {
  std::size_t count = 0;
  for (const Result& r : results.runs) count += r.status.ok() ? 0 : 1;
  return count;
}

/// "Means over the 214 of 216 runs that finished; ..." : how the tables' means treat unfinished runs.
template <class Result>
std::string FinishedRunsNote(const std::vector<Result>& runs) {
  std::size_t finished = 0;
  for (const Result& r : runs) finished += r.status.ok() ? 1 : 0;
  return fmt::format(
      "Means over the {} of {} runs that finished (status ok); runs that diverged or failed are left out of every "
      "mean (a cell says \"(k of n runs)\" when it lost some) and listed under \"Runs that did not finish\".\n\n",
      finished, runs.size());
}

/// The markdown section listing the runs that did not finish (run index, swept values, status, tick, time,
/// reason); empty if every run finished.
template <class Result, class Config>
std::string UnfinishedRunsMarkdown(const ConfigSchema<Config>& schema, const std::vector<SweepAxis>& axes,
                                   const SweepResults<Result>& results) {
  const std::size_t unfinished = UnfinishedRuns(results);
  if (unfinished == 0) return "";
  std::string out = fmt::format(
      "\n## Runs that did not finish: {} of {} runs\n\n| run | swept values | status | tick | time [s] | reason |\n"
      "|---|---|---|---|---|---|\n",
      unfinished, results.runs.size());
  for (std::size_t i = 0; i < results.runs.size(); ++i) {
    const Result& r = results.runs[i];
    if (r.status.ok()) continue;
    std::string reason;  // one table cell: '|' escaped, line breaks as spaces
    for (const char c : r.status.reason) reason += c == '|' ? std::string("\\|") : std::string(1, c == '\n' ? ' ' : c);
    out += fmt::format("| {} | {} | {} | {} | {:g} | {} |\n", results.run_indices.at(i),
                       SweptValues(schema, axes, r.config), r.status.name(), r.status.tick, r.status.time_sec, reason);
  }
  return out;
}

/// "idlearn: 1 of 2 runs did not finish: run 1 (learning_rate=1e+06) diverged at tick 12; exit code 3\n", or
/// empty if every run finished.
template <class Result, class Config>
std::string UnfinishedRunsLine(const ConfigSchema<Config>& schema, const std::vector<SweepAxis>& axes,
                               const SweepResults<Result>& results) {
  const std::size_t unfinished = UnfinishedRuns(results);
  if (unfinished == 0) return "";
  std::string which;
  for (std::size_t i = 0; i < results.runs.size(); ++i) {
    const Result& r = results.runs[i];
    if (r.status.ok()) continue;
    const std::string values = SweptValues(schema, axes, r.config);
    which += fmt::format("{}run {}{} {} at tick {}", which.empty() ? "" : "; ", results.run_indices.at(i),
                         values.empty() ? "" : " (" + values + ")", r.status.name(), r.status.tick);
  }
  return fmt::format("idlearn: {} of {} runs did not finish: {}; exit code {}\n", unfinished, results.runs.size(),
                     which, kExitRunsDidNotFinish);
}

/// 0 if every run of `results` finished, else kExitRunsDidNotFinish.
template <class Result>
int SweepExitCode(const SweepResults<Result>& results) {
  return UnfinishedRuns(results) == 0 ? 0 : kExitRunsDidNotFinish;
}

}  // namespace idlearn
