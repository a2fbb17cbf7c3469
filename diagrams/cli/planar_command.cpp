#include "diagrams/cli/planar_command.h"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <utility>
#include <vector>

#include "diagrams/cli/merged_sweep.h"
#include "diagrams/cli/streamed_log_file.h"
#include "diagrams/cli/sweep_command.h"
#include "diagrams/planar/planar_config_schema.h"
#include "diagrams/planar/planar_scenario.h"

namespace idlearn {
namespace {

std::string RunFileName(std::size_t index, const PlanarConfig& config) {
  std::string variant = VariantName(config.variant);
  std::replace(variant.begin(), variant.end(), '+', '_');
  return fmt::format("run{:04d}_{}_lr{:g}_noise{:g}_seed{}.csv", index, variant, config.learning_rate, config.noise_std,
                     config.seed);
}

}  // namespace

PlanarScenarioFile LoadPlanarScenarioFile(const ScenarioDocument& document, const std::string& source) {
  return ApplyScenarioDocument(PlanarConfigSchema(), document, source);
}

int RunPlanarDocument(const ScenarioDocument& document, const std::string& source, const RunOptions& options) {
  const PlanarScenarioFile file = LoadPlanarScenarioFile(document, source);
  const std::string out_dir = OutputFolder(file.name, options);
  const SweepResults<PlanarRunResult> results = RunScenarioSweep<PlanarRunResult>(
      PlanarConfigSchema(), file, options, [&](const PlanarConfig& config, std::size_t index) {
        if (!config.log_csv) return PlanarScenario(config).Run();
        // The log is streamed to its file as the run goes (memory does not grow with the run's length).
        StreamedLogFile log(out_dir + "/" + RunFileName(index, config));
        const PlanarRunResult result = PlanarScenario(config).Run(&log.stream());
        log.Commit();
        return result;
      });
  std::vector<std::pair<std::string, std::string>> outputs;
  const std::string table =
      TableMarkdown(file, results.runs) + UnfinishedRunsMarkdown(PlanarConfigSchema(), file.sweep, results);
  outputs.emplace_back("summary.json", SummaryJson(file, results));
  outputs.emplace_back("table.md", table);
  WriteOutputs(out_dir, outputs);
  std::cout << table << "\n"
            << TimingReport(results) << fmt::format("\nOutputs: {}/summary.json, {}/table.md\n", out_dir, out_dir);
  std::cerr << UnfinishedRunsLine(PlanarConfigSchema(), file.sweep, results);
  return SweepExitCode(results);
}

std::string PlanarDocumentDot(const ScenarioDocument& document, const std::string& source) {
  const PlanarScenarioFile file = LoadPlanarScenarioFile(document, source);
  return PlanarScenario(ExpandSweep(PlanarConfigSchema(), file).front()).diagram().ToDot();
}

MergedReport MergePlanarShards(const MergedSweep& sweep) {
  const PlanarScenarioFile file = RebuildScenarioFile(PlanarConfigSchema(), sweep);
  const SweepResults<PlanarRunResult> results =
      RebuildSweepResults<PlanarRunResult>(ExpandSweep(PlanarConfigSchema(), file), sweep, &PlanarRunFromRecord);
  return {SummaryJson(file, results),
          TableMarkdown(file, results.runs) + UnfinishedRunsMarkdown(PlanarConfigSchema(), file.sweep, results),
          UnfinishedRuns(results)};
}

std::string DescribePlanarKeys() { return PlanarConfigSchema().Describe(PlanarConfig()); }

}  // namespace idlearn
