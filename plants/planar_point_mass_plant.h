#pragma once
/// @file
/// The paper's planar 2-DoF system (eq. 12, true M = 5 I): a point mass on two prismatic joints.
///
/// Friction (unknown to the learning model), per joint, opposing motion: the mass is driven by
/// tau - f(qdot) with f(v) = b v + (Fc + (Fs - Fc) exp(-(v/vs)^2)) tanh(v/v_eps). Defaults: viscous
/// b = 2.0 N s/m, Coulomb Fc = 1.0 N, static Fs = 1.5 N, Stribeck velocity vs = 0.1 m/s, smoothing
/// velocity v_eps = 0.01 m/s (see plants/joint_friction.h).

#include "plants/joint_friction.h"
#include "plants/simbody_plant.h"

namespace idlearn {

/// A point mass m moving in the ground x-y plane on two sliders, x then y (q = (x, y) in m, qdot in
/// m/s, tau = (F_x, F_y) in N). Gravity acts along -z, perpendicular to the plane, so it does no work:
/// m qddot = tau - f(qdot), M = m I. Ports and state as SimbodyPlant ("tau" in, "q" and "qdot" out).
class PlanarPointMassPlant final : public SimbodyPlant {
 public:
  /// Physical parameters.
  struct Params {
    double mass_kg = 5.0;              ///< m, kg, finite and > 0
    JointFriction::Params friction{};  ///< coefficients shared by both sliders (units N, m/s)
    bool enable_friction = true;       ///< false: frictionless, m qddot = tau
  };

  /// The paper's system with default Params (m = 5 kg, friction on).
  PlanarPointMassPlant();
  /// Builds the Simbody system. Throws std::invalid_argument naming the field and its allowed range
  /// for a non-positive or non-finite mass, or (with enable_friction) invalid friction coefficients.
  explicit PlanarPointMassPlant(const Params& params);

  const Params& params() const { return params_; }

 private:
  Params params_;
};

}  // namespace idlearn
