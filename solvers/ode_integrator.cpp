#include "solvers/ode_integrator.h"

#include <cmath>
#include <stdexcept>
#include <utility>

#include "solvers/arkode_explicit_integrator.h"
#include "solvers/cvode_integrator.h"

namespace idlearn {

namespace {
constexpr const char* kAllowedKindNames = "\"arkode\", \"cvode_adams\", \"cvode_bdf\"";
}  // namespace

IntegratorKind ParseIntegratorKind(const std::string& name) {
  if (name == "arkode") return IntegratorKind::kArkodeExplicit;
  if (name == "cvode_adams") return IntegratorKind::kCvodeAdams;
  if (name == "cvode_bdf") return IntegratorKind::kCvodeBdf;
  throw std::invalid_argument("ParseIntegratorKind: unknown integrator \"" + name + "\"; allowed values are " +
                              kAllowedKindNames);
}

std::string IntegratorKindName(IntegratorKind kind) {
  switch (kind) {
    case IntegratorKind::kArkodeExplicit:
      return "arkode";
    case IntegratorKind::kCvodeAdams:
      return "cvode_adams";
    case IntegratorKind::kCvodeBdf:
      return "cvode_bdf";
  }
  throw std::invalid_argument("IntegratorKindName: invalid IntegratorKind value " +
                              std::to_string(static_cast<int>(kind)));
}

std::unique_ptr<OdeIntegrator> MakeOdeIntegrator(int size, OdeRightHandSide rhs, const IntegratorSettings& settings) {
  if (size < 1) {
    throw std::invalid_argument("MakeOdeIntegrator: size = " + std::to_string(size) + " must be >= 1");
  }
  if (!rhs) throw std::invalid_argument("MakeOdeIntegrator: rhs must be a callable right-hand side (got empty)");
  // The negated comparisons also reject NaN.
  if (!(settings.relative_tolerance > 0.0) || !std::isfinite(settings.relative_tolerance)) {
    throw std::invalid_argument("MakeOdeIntegrator: relative_tolerance = " +
                                std::to_string(settings.relative_tolerance) + " must be finite and > 0");
  }
  if (!(settings.absolute_tolerance > 0.0) || !std::isfinite(settings.absolute_tolerance)) {
    throw std::invalid_argument("MakeOdeIntegrator: absolute_tolerance = " +
                                std::to_string(settings.absolute_tolerance) + " must be finite and > 0");
  }
  if (settings.max_steps_per_interval < 1) {
    throw std::invalid_argument("MakeOdeIntegrator: max_steps_per_interval = " +
                                std::to_string(settings.max_steps_per_interval) + " must be >= 1");
  }
  switch (settings.kind) {
    case IntegratorKind::kArkodeExplicit:
      return std::make_unique<ArkodeExplicitIntegrator>(size, std::move(rhs), settings);
    case IntegratorKind::kCvodeAdams:
    case IntegratorKind::kCvodeBdf:
      return std::make_unique<CvodeIntegrator>(size, std::move(rhs), settings);
  }
  throw std::invalid_argument("MakeOdeIntegrator: invalid settings.kind value " +
                              std::to_string(static_cast<int>(settings.kind)) + "; allowed kinds are " +
                              kAllowedKindNames);
}

}  // namespace idlearn
