#include "diagrams/cli/planar_command.h"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>
#include <vector>

#include "diagrams/cli/atomic_file.h"
#include "diagrams/cli/progress_line.h"
#include "diagrams/cli/sweep_runner.h"
#include "diagrams/planar/planar_config_schema.h"
#include "diagrams/planar/planar_scenario.h"
#include "solvers/percentiles.h"

namespace idlearn {
namespace {

std::string RunFileName(std::size_t index, const PlanarRunResult& r) {
  std::string variant = VariantName(r.config.variant);
  std::replace(variant.begin(), variant.end(), '+', '_');
  return fmt::format("run{:04d}_{}_lr{:g}_noise{:g}_seed{}.csv", index, variant, r.config.learning_rate,
                     r.config.noise_std, r.config.seed);
}

}  // namespace

PlanarScenarioFile LoadPlanarScenarioFile(const ScenarioDocument& document, const std::string& source) {
  return ApplyScenarioDocument(PlanarConfigSchema(), document, source);
}

int RunPlanarDocument(const ScenarioDocument& document, const std::string& source, const RunOptions& options) {
  const PlanarScenarioFile file = LoadPlanarScenarioFile(document, source);
  const std::string out_dir = options.out_dir.empty() ? "out/" + file.name : options.out_dir;
  const std::vector<PlanarConfig> runs = ExpandSweep(PlanarConfigSchema(), file);
  const int threads = options.threads > 0 ? options.threads : file.threads;
  const int workers = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::cerr << fmt::format("idlearn: scenario '{}': {} run(s) on {} thread(s)\n", file.name, runs.size(),
                           std::min<std::size_t>(workers, runs.size()));
  ProgressLine progress(stderr, ProgressLine::IsTerminal(stderr));
  const auto start = std::chrono::steady_clock::now();
  const std::vector<PlanarRunResult> results = RunSweep<PlanarRunResult>(
      runs, workers, [](const PlanarConfig& config) { return PlanarScenario(config).Run(); },
      [&](int done, int total) {
        if (!options.quiet) progress.Report(done, total);
      });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  std::filesystem::create_directories(out_dir);
  for (std::size_t i = 0; i < results.size(); ++i) {
    if (results[i].config.log_csv) WriteFileAtomically(out_dir + "/" + RunFileName(i, results[i]), results[i].csv_log);
  }
  const std::string table = TableMarkdown(file, results);
  WriteFileAtomically(out_dir + "/summary.json", SummaryJson(file, results, wall));
  WriteFileAtomically(out_dir + "/table.md", table);

  std::cout << table << "\n";
  std::vector<double> run_wall, tick_median, tick_p99;
  double tick_max = 0.0;
  std::int64_t rejected = 0;
  for (const PlanarRunResult& r : results) {
    run_wall.push_back(r.wall_seconds);
    tick_median.push_back(r.tick_median_us);
    tick_p99.push_back(r.tick_p99_us);
    tick_max = std::max(tick_max, r.tick_max_us);
    rejected += r.rejected_samples;
  }
  const SampleSummary run_summary = SummarizeSamples(run_wall);
  std::cout << fmt::format(
      "## Timing ({} runs, {} worker threads, {} hardware threads)\n\n"
      "- sweep wall time: {:.3f} s\n"
      "- per run wall time: median {:.4f} s, p95 {:.4f} s, max {:.4f} s\n"
      "- per control tick (Simulator::Step, controller + plant integration): median of run medians {:.1f} us, "
      "median of run p99s {:.1f} us, max {:.1f} us\n"
      "- rejected (non-finite) samples: {}\n\n"
      "Outputs: {}/summary.json, {}/table.md\n",
      results.size(), std::min<std::size_t>(workers, runs.size()), std::thread::hardware_concurrency(), wall,
      run_summary.median, run_summary.p95, run_summary.max, SummarizeSamples(tick_median).median,
      SummarizeSamples(tick_p99).median, tick_max, rejected, out_dir, out_dir);
  return 0;
}

std::string PlanarDocumentDot(const ScenarioDocument& document, const std::string& source) {
  const PlanarScenarioFile file = LoadPlanarScenarioFile(document, source);
  return PlanarScenario(ExpandSweep(PlanarConfigSchema(), file).front()).diagram().ToDot();
}

std::string DescribePlanarKeys() { return PlanarConfigSchema().Describe(PlanarConfig()); }

}  // namespace idlearn
