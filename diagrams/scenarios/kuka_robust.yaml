# Beyond the paper: the KUKA LWR 4+ study of Tables II and III with a noise floor of the GP per joint.
# The same arm, disturbances, policies I-IV, learning rates, variants and seeds as kuka_tables (see its
# comments); the one option changed is the lower bound of the GP's noise level sigma_y on joints 1-5,
# 0.1 N m instead of kuka_tables' single 0.05 N m (joints 6 and 7 keep 0.05). Their targets
# tau - tau_model(qdd_a) carry the acceleration noise times inertias of up to kg m^2, about 0.1 N m; at rest
# (nearly one repeated input, stiction making any torque below breakaway consistent with the window) a GP
# allowed less noise than that follows it. The wrist's torques are a hundred times smaller, and a higher
# floor there shuts its GP off (docs/results.md, "kuka_robust").
name: kuka_robust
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
  lower:
    noise_std_per_joint: [0.1, 0.1, 0.1, 0.1, 0.1, 0, 0]  # 0 = gp.lower.noise_std, 0.05 (kuka_tables: 0.05 on every joint)
sweep:
  policy: [1, 2, 3, 4]
  learning_rate: [0.2, 0.05, 0.01]
  variant: [CONST, GP+CONST]
  seed: [1, 2, 3]
