#pragma once
/// @file
/// Reads scenario YAML (plus `--set key=value` overrides) into a validated ScenarioFile.

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "diagrams/scenario_config.h"

namespace idlearn {

/// Invalid configuration: the message names the key and the allowed values or range.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Parses `yaml_text` (nested maps; keys are joined with '.', e.g. gp.window_size), then applies each
/// override "key=value" (value in YAML syntax, e.g. sweep.seed=[1,2]) and validates every value and every
/// sweep entry. `source` names the text in messages. Throws ConfigError for an unknown key (listing the
/// valid keys), a value of the wrong type, or a value out of its range (naming the range).
ScenarioFile LoadScenarioFile(const std::string& yaml_text, const std::string& source,
                              const std::vector<std::string>& overrides = {});

/// Every key a scenario file accepts.
std::vector<std::string> ValidConfigKeys();
/// One line per key: name, allowed range, default and meaning (for --help and docs).
std::string DescribeConfigKeys();
/// The (key, value) pairs of `config`, values as YAML scalars.
std::vector<std::pair<std::string, std::string>> FlattenConfig(const ScenarioConfig& config);

}  // namespace idlearn
