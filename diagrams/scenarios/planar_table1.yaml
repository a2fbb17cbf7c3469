# Table I and Fig. 2: the planar study's 216-run sweep (noise x learning rate x variant x seed).
# The paper's planar 2-D study (Section IV-A): a 5 kg point mass on two sliders
# (true M = 5 I, eq. 12) with friction and stiction, controlled through the approximate model
# M_hat = 2.5 I (eq. 13) at 100 Hz along a 5 s figure eight; noise on measured positions.
name: planar_table1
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
  window_size: 50
  min_points: 50
  kappa: 0.1
  epsilon: 0.5
  gradient_steps: 1
  step_size: 1.0
  initial: {noise_std: 10.0, signal_std: 3.0, length_scale: 1.0}
  lower: {noise_std: 1.0e-2, signal_std: 1.0e-4, length_scale: 1.0e-3}
  upper: {noise_std: 1.0e3, signal_std: 1.0e3, length_scale: 1.0e3}
integrator:
  kind: arkode
  relative_tolerance: 1.0e-8
  absolute_tolerance: 1.0e-8
sweep:
  variant: [CONST, GP+CONST]
  noise_std: [1.0e-2, 1.0e-3, 1.0e-4, 1.0e-5]
  learning_rate: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9]
  seed: [1, 2, 3]
