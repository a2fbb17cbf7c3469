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

#include "diagrams/cli/bench_tick_command.h"
#include "diagrams/cli/dynamics_command.h"
#include "diagrams/cli/embedded_scenarios.h"
#include "diagrams/cli/merge_command.h"
#include "diagrams/cli/scenario_document.h"
#include "diagrams/cli/scenario_kind.h"
#include "diagrams/cli/unfinished_runs.h"
#include "diagrams/config_error.h"

namespace {

using namespace idlearn;

constexpr int kExitRuntimeError = 1;
constexpr int kExitUsageError = 2;
static_assert(kExitRunsDidNotFinish != kExitUsageError && kExitRunsDidNotFinish != kExitRuntimeError);
constexpr const char* kExitCodes =
    "Exit codes: 0 every run finished (status ok); 1 a runtime error outside the runs; 2 bad input (nothing run, "
    "nothing written); 3 every output written, but at least one run diverged or failed (listed in table.md and on "
    "stderr; status in summary.json). See docs/runs.md.\n";
constexpr const char* kDefaultScenario = "planar_table1";

/// Reads CONFIG (a provided scenario name or a YAML file path) and the overrides; `source` names it.
ScenarioDocument LoadDocument(const std::string& config, const std::vector<std::string>& overrides,
                              std::string& source) {
  if (const EmbeddedScenario* embedded = FindEmbeddedScenario(config)) {
    source = embedded->name;
    return ReadScenarioDocument(embedded->yaml, source, overrides);
  }
  std::string names;
  for (const auto& s : EmbeddedScenarios()) names += (names.empty() ? "" : ", ") + s.name;
  const std::string text = ReadScenarioFileText(config, names);
  source = config;
  return ReadScenarioDocument(text, source, overrides);
}

std::string DescribeAllKeys() {
  std::string text =
      "  name                                 label of the scenario in reports and of its output folder\n"
      "  scenario                             scenario kind: ";
  for (const ScenarioKind& kind : ScenarioKinds()) text += kind.name + (&kind == &ScenarioKinds().back() ? "" : ", ");
  text += " (default " + ScenarioKinds().front().name +
          ")\n"
          "  threads                              worker threads, integer in [0, 256] (0 = all cores)\n"
          "  sweep.<key>                          a list of values of any key below; every combination is one run,\n"
          "                                       the first axis listed outermost\n";
  for (const ScenarioKind& kind : ScenarioKinds())
    text += "Keys of scenario: " + kind.name + "\n" + kind.describe_keys();
  return text;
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
  RunOptions options;
  CLI::App* run = app.add_subcommand("run", "Run a scenario or sweep; write DIR/summary.json and DIR/table.md");
  run->add_option("config", config, "Provided scenario name (see `idlearn list`) or path of a YAML scenario file")
      ->capture_default_str();
  run->add_option("--set", overrides,
                  "Override a key, key=value in YAML syntax (repeatable), e.g. "
                  "--set gp.window_size=100 --set sweep.seed=[1,2]");
  run->add_option(
      "--out", options.out_dir,
      "Output directory (default: out/<scenario name>; with --shard K/N: out/<scenario name>/shard-K-of-N)");
  run->add_option("--threads", options.threads, "Worker threads (default: the file's `threads`, else all cores)")
      ->check(CLI::Range(0, 256));
  run->add_flag("--quiet", options.quiet, "No progress line");
  std::string shard;
  run->add_option("--shard", shard,
                  "Run only shard K of N of the sweep (K in [1, N], N at most the number of runs): the runs i with "
                  "i mod N = K - 1, keeping their sweep indices; default output directory "
                  "out/<scenario name>/shard-K-of-N. Combine the N folders with `idlearn merge`");
  run->footer(std::string(kExitCodes) + "Configuration keys (nested YAML maps, or dotted for --set):\n" +
              DescribeAllKeys());

  std::string fit_config = "kuka_fit";
  std::vector<std::string> fit_overrides;
  RunOptions fit_options;
  CLI::App* fit_rbd =
      app.add_subcommand("fit-rbd",
                         "Fit the KUKA rigid-body model to an excitation experiment (a kuka_fit scenario); write "
                         "DIR/fitted_model.urdf and DIR/fit_summary.json");
  fit_rbd->add_option("config", fit_config, "Provided kuka_fit scenario name or path of a YAML kuka_fit file")
      ->capture_default_str();
  fit_rbd->add_option("--set", fit_overrides, "Override a key, key=value in YAML syntax (repeatable)");
  fit_rbd->add_option("--out", fit_options.out_dir, "Output directory (default: out/<scenario name>)");

  MergeRequest merge_request;
  CLI::App* merge = AddMergeCommand(app, merge_request);
  app.footer(kExitCodes);
  CLI::App* list = app.add_subcommand("list", "Name the provided scenarios");
  std::string dot_config = kDefaultScenario;
  std::vector<std::string> dot_overrides;
  CLI::App* dot = app.add_subcommand("dot", "Print a scenario's diagram (first run of its sweep) as Graphviz");
  dot->add_option("config", dot_config, "Provided scenario name or YAML path")->capture_default_str();
  dot->add_option("--set", dot_overrides, "Override a key, key=value");
  DynamicsRequest dynamics_request;
  CLI::App* dynamics = AddDynamicsCommand(app, dynamics_request);
  BenchTickRequest bench_tick_request;
  CLI::App* bench_tick = AddBenchTickCommand(app, bench_tick_request);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitUsageError;
  }
  try {
    if (*run) {
      if (!shard.empty()) options.shard = SweepShard::Parse(shard);
      std::string source;
      const ScenarioDocument document = LoadDocument(config, overrides, source);
      return ScenarioKindOf(document, source).run(document, source, options);
    }
    if (*fit_rbd) {
      std::string source;
      const ScenarioDocument document = LoadDocument(fit_config, fit_overrides, source);
      const ScenarioKind& kind = ScenarioKindOf(document, source);
      if (kind.name != "kuka_fit") {
        throw ConfigError(source + ": fit-rbd runs kuka_fit scenarios, this one is of kind '" + kind.name +
                          "' (use `idlearn run`)");
      }
      return kind.run(document, source, fit_options);
    }
    if (*merge) return RunMergeCommand(merge_request, std::cout);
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
    if (*dynamics) return RunDynamicsCommand(dynamics_request, std::cout, std::cerr);
    if (*bench_tick) {
      std::string source;
      const ScenarioDocument document = LoadDocument(bench_tick_request.config, bench_tick_request.overrides, source);
      return RunBenchTickCommand(document, source, bench_tick_request, std::cout);
    }
    if (*dot) {
      std::string source;
      const ScenarioDocument document = LoadDocument(dot_config, dot_overrides, source);
      std::cout << ScenarioKindOf(document, source).dot(document, source);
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
