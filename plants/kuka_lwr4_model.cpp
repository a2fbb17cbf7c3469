#include "plants/kuka_lwr4_model.h"

#include "plants/urdf_chain_reader.h"

namespace idlearn {

const std::string& KukaLwr4Urdf() {
  static const std::string text =
#include "kuka_lwr4_urdf.inc"
      ;
  return text;
}

RigidBodyChain KukaLwr4Chain() { return ReadUrdfChain(KukaLwr4Urdf(), "kuka_lwr4"); }

const std::string& KukaLwr4FittedUrdf() {
  static const std::string text =
#include "kuka_lwr4_fitted_urdf.inc"
      ;
  return text;
}

RigidBodyChain KukaLwr4FittedChain() { return ReadUrdfChain(KukaLwr4FittedUrdf(), "kuka_lwr4_fitted"); }

std::vector<JointFriction::Params> KukaLwr4JointFriction() {
  constexpr double kViscous[7] = {0.674, 0.747, 0.308, 0.842, 0.838, 0.233, 0.193};  // N m s/rad
  constexpr double kCoulomb[7] = {1.0, 1.0, 0.6, 0.6, 0.3, 0.15, 0.1};               // N m
  constexpr double kStictionExcess = 0.6;                                            // Fs - Fc, in units of Fc
  std::vector<JointFriction::Params> friction(7);
  for (int i = 0; i < 7; ++i) {
    friction[i].viscous = kViscous[i];
    friction[i].coulomb = kCoulomb[i];
    friction[i].static_friction = (1.0 + kStictionExcess) * kCoulomb[i];
    friction[i].stribeck_velocity = 0.05;   // rad/s
    friction[i].smoothing_velocity = 0.02;  // rad/s
  }
  return friction;
}

}  // namespace idlearn
