#pragma once
/// @file
/// The provided scenario files (diagrams/scenarios/*.yaml), compiled into the program.

#include <string>
#include <vector>

namespace idlearn {

/// One provided scenario: its name (file name without .yaml) and YAML text.
struct EmbeddedScenario {
  std::string name;
  std::string yaml;
};

/// All provided scenarios, sorted by name.
const std::vector<EmbeddedScenario>& EmbeddedScenarios();
/// The scenario called `name`, or nullptr.
const EmbeddedScenario* FindEmbeddedScenario(const std::string& name);

}  // namespace idlearn
