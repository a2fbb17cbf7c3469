#include "diagrams/controller_variant.h"

#include <stdexcept>

namespace idlearn {

std::string VariantName(ControllerVariant variant) {
  switch (variant) {
    case ControllerVariant::kNone:
      return "NONE";
    case ControllerVariant::kConst:
      return "CONST";
    case ControllerVariant::kGpConst:
      return "GP+CONST";
  }
  return "?";
}

ControllerVariant ParseVariant(const std::string& name) {
  if (name == "NONE") return ControllerVariant::kNone;
  if (name == "CONST") return ControllerVariant::kConst;
  if (name == "GP+CONST") return ControllerVariant::kGpConst;
  throw std::invalid_argument("unknown variant '" + name + "'; allowed: NONE, CONST, GP+CONST");
}

}  // namespace idlearn
