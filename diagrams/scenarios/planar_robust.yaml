# Beyond the paper: Table I's grid (216 runs) with learning that still helps under heavy sensor noise.
# The planar study (planar_table1) with four options on, each off in planar_table1 (the paper's method);
# what each does alone and together is in docs/results.md ("Beyond the paper: planar_robust"):
#  - estimator.kind kalman: qdot and qdd_actual from a Kalman filter on a constant-acceleration model
#    (sigma 2.5e-4 m, white jerk of 100 m^2/s^5; docs/estimators.md) instead of the double differences,
#    whose acceleration noise (sqrt(6) sigma / dt^2: 245 m/s^2 at 1e-2) makes CONST drift to 1.10 m;
#  - gp.window_size 10 (and min_points 10): a short window of the latest 0.1 s, which follows the filter's
#    lag along the trajectory better than 50 points (0.5 s) do;
#  - gp.kappa 0.15 (the paper's 0.1): a little less smoothing of the prediction;
#  - gp.input_weight.q 3 and gp.input_weight.qdd 0.3: per-group length scales lambda / 3 for q and
#    lambda / 0.3 for qdd_a, so that the estimated acceleration, the noisiest input, weighs less in the
#    GP's distances (most at noise 1e-3: see docs/results.md).
# Targets (issue 9): GP+CONST / CONST <= 0.66 at noise 1e-3, <= 0.30 at 1e-4 and 1e-5, <= 1 at 1e-2, and
# CONST no worse than in planar_table1 at every noise level.
name: planar_robust
scenario: planar
duration_sec: 5.0
control_period_sec: 0.01
learning_rate: 0.5
noise_std: 1.0e-4
seed: 1
offset:
  smoothing: 1.0          # beta = 1: the applied offset is the raw online-gradient offset
policy:
  kp: 0.0                 # pure feedforward of the reference acceleration: w is the only feedback
  kd: 0.0
model:
  mass_kg: 2.5
plant:
  mass_kg: 5.0
  friction:
    enabled: true
    viscous: 2.0
    coulomb: 1.0
    static: 1.5
    stribeck_velocity: 0.1
    smoothing_velocity: 0.01
gp:
  window_size: 10
  min_points: 10
  kappa: 0.15
  epsilon: 0.5
  gradient_steps: 1
  step_size: 1.0
  initial: {noise_std: 10.0, signal_std: 3.0, length_scale: 1.0}
  lower: {noise_std: 1.0e-2, signal_std: 1.0e-4, length_scale: 1.0e-3}
  upper: {noise_std: 1.0e3, signal_std: 1.0e3, length_scale: 1.0e3}
  input_weight: {q: 3.0, qdot: 1.0, qdd: 0.3}
estimator:
  kind: kalman
  measurement_std: 2.5e-4
  jerk_psd: 100.0
integrator:
  kind: arkode
  relative_tolerance: 1.0e-8
  absolute_tolerance: 1.0e-8
sweep:
  variant: [CONST, GP+CONST]
  noise_std: [1.0e-2, 1.0e-3, 1.0e-4, 1.0e-5]
  learning_rate: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
  seed: [1, 2, 3]
