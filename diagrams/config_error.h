#pragma once
/// @file
/// The error thrown for invalid scenario configuration.

#include <stdexcept>

namespace idlearn {

/// Invalid configuration: the message names the source, the key and the allowed values or range.
class ConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

}  // namespace idlearn
