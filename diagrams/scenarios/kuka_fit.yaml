# Baseline rigid-body fit of the KUKA LWR 4+: 30 s sum-of-sines excitation, Ceres fit from masses x 1.3.
name: kuka_fit
scenario: kuka_fit
duration_sec: 30.0
model:
  mass_scale: 1.3
fit:
  prior_weight: 0.001
  held_out_fraction: 0.2
