// The idlearn command-line runner: run provided or user scenarios, list them, draw their diagrams.

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "diagrams/config_loader.h"
#include "diagrams/embedded_scenarios.h"
#include "diagrams/planar_scenario.h"
#include "diagrams/results_report.h"
#include "diagrams/sweep_runner.h"

namespace {

using namespace idlearn;

constexpr int kExitRuntimeError = 1;
constexpr int kExitUsageError = 2;
constexpr const char* kDefaultScenario = "planar_table1";

/// Reads CONFIG: a provided scenario name or a YAML file path.
ScenarioFile LoadConfig(const std::string& config, const std::vector<std::string>& overrides) {
  if (const EmbeddedScenario* embedded = FindEmbeddedScenario(config)) {
    return LoadScenarioFile(embedded->yaml, embedded->name, overrides);
  }
  std::ifstream stream(config);
  if (!stream) {
    std::string names;
    for (const auto& s : EmbeddedScenarios()) names += (names.empty() ? "" : ", ") + s.name;
    throw ConfigError("'" + config + "' is neither a readable file nor a provided scenario (" + names + ")");
  }
  std::stringstream text;
  text << stream.rdbuf();
  return LoadScenarioFile(text.str(), config, overrides);
}

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0.0;
  std::sort(values.begin(), values.end());
  return values[std::min(values.size() - 1, static_cast<std::size_t>(p * static_cast<double>(values.size())))];
}

std::string RunFileName(std::size_t index, const RunResult& r) {
  std::string variant = VariantName(r.config.variant);
  std::replace(variant.begin(), variant.end(), '+', '_');
  return fmt::format("run{:04d}_{}_lr{:g}_noise{:g}_seed{}.csv", index, variant, r.config.learning_rate,
                     r.config.noise_std, r.config.seed);
}

int Run(const std::string& config, const std::vector<std::string>& overrides, std::string out_dir, int threads,
        bool quiet) {
  const ScenarioFile file = LoadConfig(config, overrides);
  if (out_dir.empty()) out_dir = "out/" + file.name;
  const std::vector<ScenarioConfig> runs = ExpandSweep(file);
  if (threads <= 0) threads = file.threads;
  const int workers = threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::cerr << fmt::format("idlearn: scenario '{}': {} run(s) on {} thread(s)\n", file.name, runs.size(),
                           std::min<std::size_t>(workers, runs.size()));
  const auto start = std::chrono::steady_clock::now();
  const std::vector<RunResult> results = RunSweep(runs, workers, [&](int done, int total) {
    if (!quiet)
      std::cerr << fmt::format("\r  [{:>4}/{}] runs done", done, total) << (done == total ? "\n" : "") << std::flush;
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
  for (const RunResult& r : results) {
    run_wall.push_back(r.wall_seconds);
    tick_median.push_back(r.tick_median_us);
    tick_p99.push_back(r.tick_p99_us);
    tick_max = std::max(tick_max, r.tick_max_us);
    rejected += r.rejected_samples;
  }
  std::cout << fmt::format(
      "## Timing ({} runs, {} worker threads, {} hardware threads)\n\n"
      "- sweep wall time: {:.3f} s\n"
      "- per run wall time: median {:.4f} s, p95 {:.4f} s, max {:.4f} s\n"
      "- per control tick (Simulator::Step, controller + plant integration): median of run medians {:.1f} us, "
      "median of run p99s {:.1f} us, max {:.1f} us\n"
      "- rejected (non-finite) samples: {}\n\n"
      "Outputs: {}/summary.json, {}/table.md\n",
      results.size(), std::min<std::size_t>(workers, runs.size()), std::thread::hardware_concurrency(), wall,
      Percentile(run_wall, 0.5), Percentile(run_wall, 0.95), Percentile(run_wall, 1.0), Percentile(tick_median, 0.5),
      Percentile(tick_p99, 0.5), tick_max, rejected, out_dir, out_dir);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "idlearn: online learning of inverse-dynamics modelling errors (offset adaptation + drifting GP).\n"
      "Runs the provided scenario diagrams and user scenario files."};
  app.require_subcommand(1);
  app.set_help_all_flag("--help-all", "Show help of every subcommand");

  std::string config = kDefaultScenario;
  std::vector<std::string> overrides;
  std::string out_dir;
  int threads = 0;
  bool quiet = false;
  CLI::App* run = app.add_subcommand("run", "Run a scenario or sweep; write DIR/summary.json and DIR/table.md");
  run->add_option("config", config, "Provided scenario name (see `idlearn list`) or path of a YAML scenario file")
      ->capture_default_str();
  run->add_option("--set", overrides,
                  "Override a key, key=value in YAML syntax (repeatable), e.g. "
                  "--set gp.window_size=100 --set sweep.seed=[1,2]");
  run->add_option("--out", out_dir, "Output directory (default: out/<scenario name>)");
  run->add_option("--threads", threads, "Worker threads (default: the file's `threads`, else all cores)")
      ->check(CLI::Range(0, 256));
  run->add_flag("--quiet", quiet, "No progress line");
  run->footer("Configuration keys (nested YAML maps, or dotted for --set):\n" + DescribeConfigKeys());

  CLI::App* list = app.add_subcommand("list", "Name the provided scenarios");
  std::string dot_config = kDefaultScenario;
  std::vector<std::string> dot_overrides;
  CLI::App* dot = app.add_subcommand("dot", "Print a scenario's diagram (first run of its sweep) as Graphviz");
  dot->add_option("config", dot_config, "Provided scenario name or YAML path")->capture_default_str();
  dot->add_option("--set", dot_overrides, "Override a key, key=value");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsageError;
  }
  try {
    if (*run) return Run(config, overrides, out_dir, threads, quiet);
    if (*list) {
      for (const EmbeddedScenario& s : EmbeddedScenarios()) {
        std::string first_comment;
        std::istringstream lines(s.yaml);
        std::getline(lines, first_comment);
        if (first_comment.rfind("# ", 0) == 0) first_comment = first_comment.substr(2);
        std::cout << fmt::format("{:<16} {}\n", s.name, first_comment);
      }
      return 0;
    }
    if (*dot) {
      const ScenarioFile file = LoadConfig(dot_config, dot_overrides);
      std::cout << PlanarScenario(ExpandSweep(file).front()).diagram().ToDot();
      return 0;
    }
  } catch (const ConfigError& e) {
    std::cerr << "idlearn: error: " << e.what() << "\n";
    return kExitUsageError;
  } catch (const std::exception& e) {
    std::cerr << "idlearn: error: " << e.what() << "\n";
    return kExitRuntimeError;
  }
  return kExitUsageError;
}
