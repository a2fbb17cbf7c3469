#include "diagrams/config_values.h"

#include <charconv>
#include <cmath>
#include <sstream>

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
