# Beyond the paper: Table I's grid at a 1 kHz control rate, qdot and qdd_actual from a Kalman filter.
# The planar study (planar_table1) with a Kalman estimator in place of the finite differences. At 1 kHz
# the paper's double differences turn 1e-5 m of position noise into about 25 m/s^2 of acceleration noise
# (1e-4 m: 245 m/s^2), and the GP learns nothing (planar_table1 at control_period_sec 0.001: GP+CONST /
# CONST 1.00 at noise 1e-4).
# Three changes from planar_table1, each documented in docs/estimators.md and docs/results.md:
#  - control_period_sec 0.001 (1000 ticks per second instead of 100);
#  - the same gains per second: the offset adapter adds eta (qdd_d - qdd_a) every tick, so the Table I
#    learning rates 0.1..0.9 become 0.01..0.09 per 1 ms tick, and the prediction smoothing kappa 0.1 per
#    10 ms tick becomes 0.02 per 1 ms tick (time constant 50 ms instead of 100 ms: measured best of 0.01,
#    0.02 and 0.1);
#  - estimator.kind kalman (constant-acceleration model, sigma 1e-5 m, white jerk of 100 m^2/s^5).
name: planar_1khz
scenario: planar
duration_sec: 5.0
control_period_sec: 0.001
learning_rate: 0.05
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
  window_size: 50
  min_points: 50
  kappa: 0.02
  epsilon: 0.5
  gradient_steps: 1
  step_size: 1.0
  initial: {noise_std: 10.0, signal_std: 3.0, length_scale: 1.0}
  lower: {noise_std: 1.0e-2, signal_std: 1.0e-4, length_scale: 1.0e-3}
  upper: {noise_std: 1.0e3, signal_std: 1.0e3, length_scale: 1.0e3}
estimator:
  kind: kalman
  measurement_std: 1.0e-5
  jerk_psd: 100.0
integrator:
  kind: arkode
  relative_tolerance: 1.0e-8
  absolute_tolerance: 1.0e-8
sweep:
  variant: [CONST, GP+CONST]
  noise_std: [1.0e-2, 1.0e-3, 1.0e-4, 1.0e-5]
  learning_rate: [0.01, 0.02, 0.03, 0.04, 0.05, 0.06, 0.07, 0.08, 0.09]
  seed: [1, 2, 3]
