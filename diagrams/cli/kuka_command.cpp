#include "diagrams/cli/kuka_command.h"

#include <fmt/format.h>

#include <iostream>
#include <utility>
#include <vector>

#include "diagrams/cli/sweep_command.h"
#include "diagrams/kuka/kuka_config_schema.h"
#include "diagrams/kuka/kuka_scenario.h"

namespace idlearn {

KukaScenarioFile LoadKukaScenarioFile(const ScenarioDocument& document, const std::string& source) {
  return ApplyScenarioDocument(KukaConfigSchema(), document, source);
}

int RunKukaDocument(const ScenarioDocument& document, const std::string& source, const RunOptions& options) {
  const KukaScenarioFile file = LoadKukaScenarioFile(document, source);
  const std::string out_dir = options.out_dir.empty() ? "out/" + file.name : options.out_dir;
  const SweepResults<KukaRunResult> results = RunScenarioSweep<KukaRunResult>(
      KukaConfigSchema(), file, options, [](const KukaConfig& config) { return KukaScenario(config).Run(); });
  const std::string table = KukaTableMarkdown(file, results.runs);
  WriteOutputs(out_dir,
               {{"summary.json", KukaSummaryJson(file, results.runs, results.wall_seconds)}, {"table.md", table}});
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
