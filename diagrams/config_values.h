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
/// Why `text` is not a number ParseConfigReal reads, as a phrase for messages ("too large for a double, whose
/// largest value is about 1.8e308"); empty if there is nothing to say beyond "not a number".
std::string ExplainNotAConfigReal(const std::string& text);
/// Parses a whole number: decimal digits with an optional sign (exact over the whole int64 range), or a number
/// ParseConfigReal reads that is a whole number of magnitude at most 2^53 (e.g. "1e3", "10.0"); returns
/// false for anything else (a fraction, a value beyond int64 or not a number at all).
bool ParseConfigInteger(const std::string& text, std::int64_t& value);
/// Parses YAML booleans (true/false, yes/no, on/off in lower, Capital or UPPER case); false if not one.
bool ParseConfigBool(const std::string& text, bool& value);

}  // namespace idlearn
