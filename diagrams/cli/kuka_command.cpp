#include "diagrams/cli/kuka_command.h"

#include <fmt/format.h>

#include <algorithm>
#include <iostream>
#include <utility>
#include <vector>

#include "diagrams/cli/sweep_command.h"
#include "diagrams/kuka/kuka_config_schema.h"
#include "diagrams/kuka/kuka_scenario.h"

namespace idlearn {
namespace {

std::string RunFileName(std::size_t index, const KukaRunResult& r) {
  std::string variant = VariantName(r.config.variant);
  std::replace(variant.begin(), variant.end(), '+', '_');
  return fmt::format("run{:04d}_policy{}_{}_lr{:g}_seed{}.csv", index, r.config.policy, variant, r.config.learning_rate,
                     r.config.seed);
}

}  // namespace

KukaScenarioFile LoadKukaScenarioFile(const ScenarioDocument& document, const std::string& source) {
  return ApplyScenarioDocument(KukaConfigSchema(), document, source);
}

int RunKukaDocument(const ScenarioDocument& document, const std::string& source, const RunOptions& options) {
  const KukaScenarioFile file = LoadKukaScenarioFile(document, source);
  const std::string out_dir = options.out_dir.empty() ? "out/" + file.name : options.out_dir;
  const SweepResults<KukaRunResult> results = RunScenarioSweep<KukaRunResult>(
      KukaConfigSchema(), file, options, [](const KukaConfig& config) { return KukaScenario(config).Run(); });
  std::vector<std::pair<std::string, std::string>> outputs;
  for (std::size_t i = 0; i < results.runs.size(); ++i) {
    if (results.runs[i].config.log_csv) outputs.emplace_back(RunFileName(i, results.runs[i]), results.runs[i].csv_log);
  }
  const std::string table = KukaTableMarkdown(file, results.runs);
  outputs.emplace_back("summary.json", KukaSummaryJson(file, results.runs, results.wall_seconds));
  outputs.emplace_back("table.md", table);
  WriteOutputs(out_dir, outputs);
  std::cout << table << "\n"
            << TimingReport(results) << fmt::format("\nOutputs: {}/summary.json, {}/table.md\n", out_dir, out_dir);
  return 0;
}

std::string KukaDocumentDot(const ScenarioDocument& document, const std::string& source) {
  const KukaScenarioFile file = LoadKukaScenarioFile(document, source);
  return KukaScenario(ExpandSweep(KukaConfigSchema(), file).front()).diagram().ToDot();
}

std::string DescribeKukaKeys() { return KukaConfigSchema().Describe(KukaConfig()); }

}  // namespace idlearn
