#include "solvers/message_number.h"

#include <cstdio>

namespace idlearn {

std::string MessageNumber(double value) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.6g", value);
  return text;
}

}  // namespace idlearn
