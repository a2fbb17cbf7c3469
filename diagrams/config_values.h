#pragma once
/// @file
/// Reading and writing scalar configuration values as text (YAML plain scalars), and numeric ranges.

#include <cstdint>
#include <limits>
#include <string>

namespace idlearn {

/// A numeric range with open or closed ends, printed as e.g. "(0, 1]". Never contains NaN or +-inf.
struct ConfigRange {
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  double min = -kInfinity;
  double max = kInfinity;
  bool min_open = false;
  bool max_open = false;

  bool Contains(double value) const;
  std::string ToString() const;

  /// (0, inf)
  static ConfigRange Positive() { return {0.0, kInfinity, true, false}; }
  /// [0, inf)
  static ConfigRange NonNegative() { return {0.0, kInfinity, false, false}; }
  /// (0, 1]
  static ConfigRange UnitInterval() { return {0.0, 1.0, true, false}; }
};

/// Shortest text that reads back as exactly `value` ("0.1", "1e-05", ".inf", ".nan").
std::string FormatConfigReal(double value);
/// Parses a decimal number or YAML's .inf/-.inf/.nan spellings; returns false if `text` is not a number.
bool ParseConfigReal(const std::string& text, double& value);
/// Parses YAML booleans (true/false, yes/no, on/off in lower, Capital or UPPER case); false if not one.
bool ParseConfigBool(const std::string& text, bool& value);

}  // namespace idlearn
