#pragma once
/// @file
/// Every parameter of the KUKA rigid-body fit (scenario kind "kuka_fit"): an excitation experiment on the
/// simulated arm and a Ceres fit of the link inertias to its measured samples.

#include <cstdint>

#include "diagrams/kuka/kuka_disturbances.h"
#include "solvers/ode_integrator.h"

namespace idlearn {

/// One excitation experiment and fit (units in the field comments; keys and ranges in KukaFitConfigSchema()).
///
/// Excitation: joint i follows q_ref_i(t) = home_i + sum_h a_ih sin(2 pi f_ih t + phi_ih), h = 1..harmonics, with
/// f_ih = base_frequency_hz h (1 + 0.13 i) (incommensurate between joints), a_ih proportional to 1/h and
/// sum_h a_ih = A_i = min(amplitude_rad, limit_i - limit_margin_rad - |home_i|), so |q_ref_i - home_i| <= A_i keeps
/// the reference limit_margin_rad inside the position limits; phases phi_ih = 2 pi frac(0.618 (7 h + i)).
/// Tracking: qdd_d = qdd_ref + kp (q_ref - q) + kd (qdot_ref - qdot) on the measured state, turned into torque by
/// the NOMINAL rigid-body model (KukaLwr4Chain(), no friction); the true arm (KukaLwr4Chain() with friction)
/// receives that torque plus bias and noise. The samples pair the commanded torque with the measured motion.
///
/// The fitted model: the fit starts from, and its prior pulls towards, KukaLwr4Chain() with every link's mass and
/// inertia multiplied by model_mass_scale (COM unchanged: every inertial parameter scaled, so the start predicts
/// model_mass_scale times the rigid-body torque). Friction is not in the model: the fitted rigid-body
/// parameters absorb what of it they can, and the rest stays in the residual.
struct KukaFitConfig {
  double duration_sec = 30.0;         ///< excitation time [s]
  double control_period_sec = 0.001;  ///< control and sample tick [s] (1 kHz)

  // Excitation trajectory and its tracking.
  int harmonics = 4;               ///< sines per joint
  double base_frequency_hz = 0.1;  ///< f0 [Hz]
  double amplitude_rad = 0.8;      ///< largest summed amplitude A per joint [rad]
  double limit_margin_rad = 0.3;   ///< distance of the reference from each position limit [rad]
  double kp = 100.0;               ///< tracking gain [1/s^2]
  double kd = 20.0;                ///< tracking gain [1/s]

  // Noise, as the KUKA study: torque bias and noise on the command, acceleration noise, encoder noise.
  std::int64_t seed = 1;          ///< seeds all noise (biases included)
  KukaDisturbances disturbances;  ///< friction of the true arm, torque, acceleration and encoder noise

  // The true arm.

  // The model the fit starts from.
  double model_mass_scale = 1.3;  ///< multiplies every link's mass and inertia of KukaLwr4Chain()

  // The fit (RigidBodyFitSettings).
  double prior_weight = 1e-3;      ///< weight of the prior towards the starting model [(N m)^2]
  int max_iterations = 200;        ///< Levenberg-Marquardt iterations per continuation stage
  double held_out_fraction = 0.2;  ///< the last fraction of the samples, held out of the fit

  IntegratorSettings integrator;  ///< SUNDIALS method for the arm
};

}  // namespace idlearn
