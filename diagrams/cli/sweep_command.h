#pragma once
/// @file
/// The part of `idlearn run` every scenario kind shares: expand the sweep, run it on the worker threads
/// with a progress report, write the output files atomically and print the timing report.

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "diagrams/cli/atomic_file.h"
#include "diagrams/cli/output_folder.h"
#include "diagrams/cli/progress_line.h"
#include "diagrams/cli/scenario_file.h"
#include "diagrams/cli/scenario_kind.h"
#include "diagrams/cli/sweep_results.h"
#include "diagrams/cli/sweep_runner.h"
#include "diagrams/cli/unfinished_runs.h"
#include "diagrams/run_status.h"
#include "solvers/percentiles.h"

namespace idlearn {

/// The output folder of a run of scenario `name`: `options.out_dir` if given, else out/<name>, or
/// out/<name>/shard-K-of-N for a shard (with the name made a safe folder name: DefaultOutputFolder).
inline std::string OutputFolder(const std::string& name, const RunOptions& options) {
  if (!options.out_dir.empty()) return options.out_dir;
  const std::string folder = DefaultOutputFolder(name);
  return options.shard ? folder + "/" + options.shard->FolderName() : folder;
}

/// Runs every configuration of `file`'s sweep (or, with `options.shard`, the shard's runs of it) with `run`
/// ((Config, index of the run in the full sweep) -> Result) on the threads `options` and the file ask for,
/// reporting progress on stderr (unless quiet). Throws ConfigError naming `--shard` before running anything
/// if the shard's N exceeds the number of runs. A run that throws does not stop the sweep: its result holds
/// its configuration and status "failed" with the message (tick 0; the scenarios' Run() records failures inside
/// a run themselves, with their tick), and every other run still runs.
template <class Result, class Config, class Run>
SweepResults<Result> RunScenarioSweep(const ConfigSchema<Config>& schema, const ScenarioFile<Config>& file,
                                      const RunOptions& options, Run run) {
  const std::vector<Config> all_configs = ExpandSweep(schema, file);
  SweepResults<Result> results;
  results.sweep_runs = all_configs.size();
  results.shard = options.shard;
  std::vector<Config> configs;
  if (options.shard) {
    results.run_indices = options.shard->Runs(all_configs.size());
    for (const std::size_t i : results.run_indices) configs.push_back(all_configs[i]);
  } else {
    for (std::size_t i = 0; i < all_configs.size(); ++i) results.run_indices.push_back(i);
    configs = all_configs;
  }
  const int threads = options.threads > 0 ? options.threads : file.threads;
  results.workers = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  results.workers = std::max(1, std::min<int>(results.workers, static_cast<int>(configs.size())));
  const std::string shard =
      options.shard ? fmt::format("shard {}: {} of {} ", options.shard->ToString(), configs.size(), all_configs.size())
                    : fmt::format("{} ", configs.size());
  std::cerr << fmt::format("idlearn: scenario '{}': {}run(s) on {} thread(s)\n", file.name, shard, results.workers);
  ProgressLine progress(stderr, ProgressLine::IsTerminal(stderr));
  const auto start = std::chrono::steady_clock::now();
  results.runs.resize(configs.size());
  RunParallel(
      configs.size(), results.workers,
      [&](std::size_t i) {
        try {
          results.runs[i] = run(configs[i], results.run_indices[i]);
        } catch (const std::exception& e) {
          Result failed;
          failed.config = configs[i];
          failed.status.kind = RunStatus::Kind::kFailed;
          failed.status.reason = e.what();
          results.runs[i] = std::move(failed);
        }
      },
      [&](int done, int total) {
        if (!options.quiet) progress.Report(done, total);
      });
  results.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return results;
}

/// Writes each (file name, content) into `out_dir` (created if missing), atomically.
inline void WriteOutputs(const std::string& out_dir, const std::vector<std::pair<std::string, std::string>>& files) {
  std::filesystem::create_directories(out_dir);
  for (const auto& [name, content] : files) WriteFileAtomically(out_dir + "/" + name, content);
}

/// The timing report of a sweep: wall times per run and per control tick (Result has wall_seconds,
/// tick_median_us, tick_p99_us, tick_max_us and rejected_samples).
template <class Result>
std::string TimingReport(const SweepResults<Result>& results) {
  std::vector<double> run_wall, tick_median, tick_p99;
  double tick_max = 0.0;
  std::int64_t rejected = 0;
  for (const Result& r : results.runs) {
    tick_max = std::max(tick_max, r.tick_max_us);
    run_wall.push_back(r.wall_seconds);
    tick_median.push_back(r.tick_median_us);
    tick_p99.push_back(r.tick_p99_us);
    rejected += r.rejected_samples;
  }
  const SampleSummary wall = SummarizeSamples(run_wall);
  return fmt::format(
      "## Timing ({} runs{}, {} worker threads, {} hardware threads)\n\n"
      "- sweep wall time: {:.3f} s\n"
      "- per run wall time: median {:.4f} s, p95 {:.4f} s, max {:.4f} s\n"
      "- per control tick (Simulator::Step, controller + plant integration): median of run medians {:.1f} us, "
      "median of run p99s {:.1f} us, max {:.1f} us\n"
      "- rejected (non-finite) samples: {}\n",
      results.runs.size(), results.shard ? " of shard " + results.shard->ToString() : "", results.workers,
      std::thread::hardware_concurrency(), results.wall_seconds, wall.median, wall.p95, wall.max,
      SummarizeSamples(tick_median).median, SummarizeSamples(tick_p99).median, tick_max, rejected);
}

}  // namespace idlearn
