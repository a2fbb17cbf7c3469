#include "diagrams/kuka/kuka_disturbances.h"

#include "plants/kuka_lwr4_model.h"

namespace idlearn {

std::vector<JointFriction::Params> KukaTrueArmFriction(const KukaDisturbances& disturbances) {
  if (!disturbances.friction_enabled || !(disturbances.friction_scale > 0.0)) return {};
  std::vector<JointFriction::Params> friction = KukaLwr4JointFriction();
  for (JointFriction::Params& f : friction) {
    f.viscous *= disturbances.friction_scale;
    f.coulomb *= disturbances.friction_scale;
    f.static_friction *= disturbances.friction_scale;
  }
  return friction;
}

}  // namespace idlearn
