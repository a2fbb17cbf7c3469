#include "diagrams/cli/kuka_command.h"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <utility>
#include <vector>

#include "diagrams/cli/merged_sweep.h"
#include "diagrams/cli/streamed_log_file.h"
#include "diagrams/cli/sweep_command.h"
#include "diagrams/kuka/kuka_config_schema.h"
#include "diagrams/kuka/kuka_scenario.h"

namespace idlearn {
namespace {

std::string RunFileName(std::size_t index, const KukaConfig& config) {
  std::string variant = VariantName(config.variant);
  std::replace(variant.begin(), variant.end(), '+', '_');
  return fmt::format("run{:04d}_policy{}_{}_lr{:g}_seed{}.csv", index, config.policy, variant, config.learning_rate,
                     config.seed);
}

}  // namespace

KukaScenarioFile LoadKukaScenarioFile(const ScenarioDocument& document, const std::string& source) {
  return ApplyScenarioDocument(KukaConfigSchema(), document, source);
}

int RunKukaDocument(const ScenarioDocument& document, const std::string& source, const RunOptions& options) {
  const KukaScenarioFile file = LoadKukaScenarioFile(document, source);
  const std::string out_dir = OutputFolder(file.name, options);
  const SweepResults<KukaRunResult> results = RunScenarioSweep<KukaRunResult>(
      KukaConfigSchema(), file, options, [&](const KukaConfig& config, std::size_t index) {
        if (!config.log_csv) return KukaScenario(config).Run();
        // The log is streamed to its file as the run goes (memory does not grow with the run's length).
        StreamedLogFile log(out_dir + "/" + RunFileName(index, config));
        const KukaRunResult result = KukaScenario(config).Run(&log.stream());
        log.Commit();
        return result;
      });
  std::vector<std::pair<std::string, std::string>> outputs;
  const std::string table =
      KukaTableMarkdown(file, results.runs) + UnfinishedRunsMarkdown(KukaConfigSchema(), file.sweep, results);
  outputs.emplace_back("summary.json", KukaSummaryJson(file, results));
  outputs.emplace_back("table.md", table);
  WriteOutputs(out_dir, outputs);
  std::cout << table << "\n"
            << TimingReport(results) << fmt::format("\nOutputs: {}/summary.json, {}/table.md\n", out_dir, out_dir);
  std::cerr << UnfinishedRunsLine(KukaConfigSchema(), file.sweep, results);
  return SweepExitCode(results);
}

std::string KukaDocumentDot(const ScenarioDocument& document, const std::string& source) {
  const KukaScenarioFile file = LoadKukaScenarioFile(document, source);
  return KukaScenario(ExpandSweep(KukaConfigSchema(), file).front()).diagram().ToDot();
}

MergedReport MergeKukaShards(const MergedSweep& sweep) {
  const KukaScenarioFile file = RebuildScenarioFile(KukaConfigSchema(), sweep);
  const SweepResults<KukaRunResult> results =
      RebuildSweepResults<KukaRunResult>(ExpandSweep(KukaConfigSchema(), file), sweep, &KukaRunFromRecord);
  return {KukaSummaryJson(file, results),
          KukaTableMarkdown(file, results.runs) + UnfinishedRunsMarkdown(KukaConfigSchema(), file.sweep, results),
          UnfinishedRuns(results)};
}

std::string DescribeKukaKeys() { return KukaConfigSchema().Describe(KukaConfig()); }

}  // namespace idlearn
