# One run of the KUKA study logged tick by tick for the trajectory figure (scripts/plot_kuka.py): policy I,
# GP+CONST at learning rate 0.01, the kuka_tables setting otherwise; DIR/run0000_*.csv holds time, q, qdot,
# goal, qdd_desired, qdd_measured, qdd_true, tau, w and psi of every tick.
name: kuka_trajectory
scenario: kuka
duration_sec: 20.0
control_period_sec: 0.001
policy: 1
variant: GP+CONST
learning_rate: 0.01
log_csv: true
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
