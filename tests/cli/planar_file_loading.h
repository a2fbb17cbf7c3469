#pragma once
/// @file
/// Loading planar scenario text the way `idlearn run` does (YAML document, then the planar schema).

#include <string>
#include <vector>

#include "diagrams/cli/planar_command.h"
#include "diagrams/cli/scenario_document.h"
#include "diagrams/planar/planar_config_schema.h"

namespace idlearn::testing {

/// `yaml_text` named `source`, with `overrides` ("key=value"), as a planar scenario file.
inline PlanarScenarioFile LoadPlanar(const std::string& yaml_text, const std::string& source,
                                     const std::vector<std::string>& overrides = {}) {
  return LoadPlanarScenarioFile(ReadScenarioDocument(yaml_text, source, overrides), source);
}

/// The runs of `file`.
inline std::vector<PlanarConfig> PlanarRuns(const PlanarScenarioFile& file) {
  return ExpandSweep(PlanarConfigSchema(), file);
}

}  // namespace idlearn::testing
