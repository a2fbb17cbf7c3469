#include "diagrams/config_values.h"

#include <cctype>
#include <charconv>
#include <cmath>
#include <sstream>
#include <system_error>

namespace idlearn {

bool ConfigRange::Contains(double value) const {
  return std::isfinite(value) && (min_open ? value > min : value >= min) && (max_open ? value < max : value <= max);
}

std::string ConfigRange::ToString() const {
  std::ostringstream s;
  s << (min_open || min == -kInfinity ? "(" : "[") << (min == -kInfinity ? "-inf" : FormatConfigReal(min)) << ", "
    << (max == kInfinity ? "inf" : FormatConfigReal(max)) << (max_open || max == kInfinity ? ")" : "]");
  return s.str();
}

std::string FormatConfigReal(double value) {
  if (std::isnan(value)) return ".nan";
  if (std::isinf(value)) return value > 0 ? ".inf" : "-.inf";
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  return std::string(buffer, result.ptr);
}

bool ParseConfigReal(const std::string& text, double& value) {
  std::string body = text;
  double sign = 1.0;
  if (!body.empty() && (body[0] == '+' || body[0] == '-')) {
    sign = body[0] == '-' ? -1.0 : 1.0;
    body.erase(0, 1);
  }
  if (body == ".inf" || body == ".Inf" || body == ".INF") {
    value = sign * ConfigRange::kInfinity;
    return true;
  }
  if (text == ".nan" || text == ".NaN" || text == ".NAN") {
    value = std::numeric_limits<double>::quiet_NaN();
    return true;
  }
  if (body.empty() || !(std::isdigit(static_cast<unsigned char>(body[0])) || body[0] == '.')) return false;
  double parsed = 0.0;
  const char* end = body.data() + body.size();
  const auto result = std::from_chars(body.data(), end, parsed);
  if (result.ec != std::errc() || result.ptr != end) return false;
  value = sign * parsed;
  return true;
}

std::string ExplainNotAConfigReal(const std::string& text) {
  std::string body = text;
  if (!body.empty() && (body[0] == '+' || body[0] == '-')) body.erase(0, 1);
  std::string lower;
  for (const char c : body) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (lower.size() > 2 && lower[0] == '0' && (lower[1] == 'x' || lower[1] == 'o' || lower[1] == 'b')) {
    return "hexadecimal, octal and binary numbers are not read; write the number in decimal";
  }
  if (lower == "inf" || lower == "infinity" || lower == "nan") return "write infinity as .inf and not-a-number as .nan";
  if (body.empty() || !(std::isdigit(static_cast<unsigned char>(body[0])) || body[0] == '.')) return "";
  double parsed = 0.0;
  const char* end = body.data() + body.size();
  const auto result = std::from_chars(body.data(), end, parsed);
  if (result.ec == std::errc::result_out_of_range && result.ptr == end) {
    // from_chars reports both overflow and underflow; a mantissa of 0 cannot overflow.
    const std::size_t exponent = lower.find('e');
    const bool tiny = exponent != std::string::npos && exponent + 1 < lower.size() && lower[exponent + 1] == '-';
    return tiny ? "too close to 0 for a double, whose smallest positive value is about 4.9e-324"
                : "too large for a double, whose largest value is about 1.8e308";
  }
  return "";
}

bool ParseConfigInteger(const std::string& text, std::int64_t& value) {
  const std::size_t digits_begin = !text.empty() && (text[0] == '+' || text[0] == '-') ? 1 : 0;
  const bool all_digits =
      text.size() > digits_begin && text.find_first_not_of("0123456789", digits_begin) == std::string::npos;
  if (all_digits) {
    const char* begin = text.data() + (text[0] == '+' ? 1 : 0);
    const char* end = text.data() + text.size();
    const auto result = std::from_chars(begin, end, value);
    return result.ec == std::errc() && result.ptr == end;
  }
  double real = 0.0;
  constexpr double kLargestExactInteger = 9007199254740992.0;  // 2^53
  if (!ParseConfigReal(text, real) || !std::isfinite(real) || real != std::floor(real) ||
      std::fabs(real) > kLargestExactInteger) {
    return false;
  }
  value = static_cast<std::int64_t>(real);
  return true;
}

bool ParseConfigBool(const std::string& text, bool& value) {
  for (const char* t : {"true", "True", "TRUE", "yes", "Yes", "YES", "on", "On", "ON"}) {
    if (text == t) {
      value = true;
      return true;
    }
  }
  for (const char* f : {"false", "False", "FALSE", "no", "No", "NO", "off", "Off", "OFF"}) {
    if (text == f) {
      value = false;
      return true;
    }
  }
  return false;
}

}  // namespace idlearn
