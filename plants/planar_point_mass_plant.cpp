#include "plants/planar_point_mass_plant.h"

#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "plants/simbody_model.h"

namespace idlearn {
namespace {

constexpr double kGravityMps2 = 9.81;  // along -z, perpendicular to the plane of motion

const PlanarPointMassPlant::Params& Validated(const PlanarPointMassPlant::Params& params) {
  if (!(params.mass_kg > 0.0) || !std::isfinite(params.mass_kg)) {
    throw std::invalid_argument("PlanarPointMassPlant::Params.mass_kg = " + std::to_string(params.mass_kg) +
                                " must be finite and > 0 (kg)");
  }
  return params;
}

std::unique_ptr<SimbodyModel> BuildModel(double mass_kg) {
  auto model = std::make_unique<SimbodyModel>();
  // The x slider carries a massless carriage; the y slider carries the point mass (no rotational inertia,
  // mass centre at the body origin), so M = m I exactly.
  const SimTK::Body::Rigid carriage(SimTK::MassProperties(0.0, SimTK::Vec3(0), SimTK::Inertia(0)));
  const SimTK::Body::Rigid point_mass(SimTK::MassProperties(mass_kg, SimTK::Vec3(0), SimTK::Inertia(0)));
  // A Slider translates along the x axis of its frames; this exact rotation maps that axis onto ground y.
  const SimTK::Rotation x_to_y(SimTK::Mat33(0, -1, 0, 1, 0, 0, 0, 0, 1), true);
  const SimTK::Transform y_axis_frame(x_to_y, SimTK::Vec3(0));
  SimTK::MobilizedBody::Slider x_slider(model->matter.Ground(), SimTK::Transform(), carriage, SimTK::Transform());
  SimTK::MobilizedBody::Slider y_slider(x_slider, y_axis_frame, point_mass, y_axis_frame);
  SimTK::Force::Gravity(model->forces, model->matter, -SimTK::ZAxis, kGravityMps2);
  return model;
}

}  // namespace

PlanarPointMassPlant::PlanarPointMassPlant() : PlanarPointMassPlant(Params{}) {}

PlanarPointMassPlant::PlanarPointMassPlant(const Params& params)
    : SimbodyPlant(
          [mass_kg = Validated(params).mass_kg] { return BuildModel(mass_kg); },
          params.enable_friction ? std::optional<JointFriction>(JointFriction(params.friction)) : std::nullopt),
      params_(params) {}

}  // namespace idlearn
