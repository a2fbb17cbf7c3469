#include "diagrams/offset_step.h"

#include <stdexcept>

namespace idlearn {

std::string OffsetStepName(OffsetStep step) { return step == OffsetStep::kPaper ? "paper" : "inertia_weighted"; }

OffsetStep ParseOffsetStep(const std::string& name) {
  if (name == "paper") return OffsetStep::kPaper;
  if (name == "inertia_weighted") return OffsetStep::kInertiaWeighted;
  throw std::invalid_argument("unknown offset step '" + name + "'; allowed: paper, inertia_weighted");
}

}  // namespace idlearn
