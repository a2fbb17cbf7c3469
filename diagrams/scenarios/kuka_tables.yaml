# Tables II and III: the KUKA LWR 4+ study, policies I-IV x learning rate x CONST / GP+CONST x 3 seeds.
# The paper's Section IV-B in simulation: the 7-DoF arm from plants/models/kuka_lwr4.urdf with joint
# friction the model does not know, a torque bias and noise on the command and acceleration noise that
# grows with the acceleration, driven at 1 kHz by sequences of joint-space LQR policies; the GP learns on
# all 7 joints (21-D inputs, window 50). The offset adapter's step is weighted by the model's inertia
# (offset.step: inertia_weighted) so that the paper's learning rates are stable on the light wrist links.
name: kuka_tables
scenario: kuka
duration_sec: 20.0
control_period_sec: 0.001
model:
  urdf: kuka_lwr4_fitted  # the fitted baseline (plants/models/kuka_lwr4_fitted.urdf)
offset:
  step: inertia_weighted
  smoothing: 1.0
noise:
  torque_bias_nm: 0.2
  torque_std_nm: 0.01
  acceleration_std: 0.05
  acceleration_relative_std: 0.05
  encoder_std_rad: 0.0
plant:
  friction:
    enabled: true
    scale: 1.0
gp:
  window_size: 50
  min_points: 50
  kappa: 0.1
  epsilon: 0.5
  gradient_steps: 1
sweep:
  policy: [1, 2, 3, 4]
  learning_rate: [0.2, 0.05, 0.01]
  variant: [CONST, GP+CONST]
  seed: [1, 2, 3]
