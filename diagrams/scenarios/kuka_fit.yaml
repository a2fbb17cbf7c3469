# Baseline rigid-body fit of the KUKA LWR 4+: 30 s sum-of-sines excitation, Ceres fit from masses x 1.3.
name: kuka_fit
scenario: kuka_fit
duration_sec: 30.0
model:
  mass_scale: 1.3
fit:
  # Link 1 turns about the vertical axis of a fixed base: its mass and COM height never reach a joint
  # torque, so only the prior decides them. 100 keeps them near the starting model (1e-3 let link 1's
  # mass drift to 0.04 kg); the held-out torque RMSE is the same (0.7186 N m) either way.
  prior_weight: 100
  held_out_fraction: 0.2
