#include "diagrams/cli/scenario_kind.h"

#include "diagrams/cli/kuka_command.h"
#include "diagrams/cli/kuka_fit_command.h"
#include "diagrams/cli/merged_sweep.h"
#include "diagrams/cli/planar_command.h"
#include "diagrams/config_error.h"

namespace idlearn {

const std::vector<ScenarioKind>& ScenarioKinds() {
  static const std::vector<ScenarioKind> kinds = {
      {"planar", &DescribePlanarKeys, &RunPlanarDocument, &PlanarDocumentDot, &MergePlanarShards},
      {"kuka", &DescribeKukaKeys, &RunKukaDocument, &KukaDocumentDot, &MergeKukaShards},
      {"kuka_fit", &DescribeKukaFitKeys, &RunKukaFitDocument, &KukaFitDocumentDot, nullptr},
  };
  return kinds;
}

const ScenarioKind& ScenarioKindOf(const ScenarioDocument& document, const std::string& source) {
  std::string name = ScenarioKinds().front().name;
  std::string where = source;
  for (const ScenarioEntry& entry : document.entries) {
    if (entry.key == "scenario" && !entry.values.empty()) {
      name = entry.values.front();
      where = entry.source;
    }
  }
  std::string names;
  for (const ScenarioKind& kind : ScenarioKinds()) {
    if (kind.name == name) return kind;
    names += (names.empty() ? "" : ", ") + kind.name;
  }
  throw ConfigError(where + ": key 'scenario': value '" + name + "' is not one of " + names);
}

}  // namespace idlearn
