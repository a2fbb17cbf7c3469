#pragma once
/// @file
/// The bounds beyond which a run counts as diverged and is stopped.

namespace idlearn {

/// A run stops with status "diverged" at the first tick at which a value of the plant state, the commanded
/// torque, the offset w or the GP feedforward Psi is not finite or exceeds its bound in magnitude. The
/// defaults are orders of magnitude beyond anything a provided scenario reaches (planar: |q| < 1 m,
/// |qdot| < 2 m/s, |tau| < 100 N; KUKA: |q| < 3 rad, |qdot| < 5 rad/s, |tau| < 200 N m), so only a run that
/// has left any meaningful range trips them.
struct DivergenceBounds {
  double max_abs_position = 1e3;  ///< bound on every joint position [m or rad]
  double max_abs_velocity = 1e4;  ///< bound on every joint velocity [m/s or rad/s]
  double max_abs_torque = 1e6;    ///< bound on every commanded torque, offset w and feedforward Psi [N or N m]
};

}  // namespace idlearn
