# Long runs: one simulated hour of the planar study's figure eight (720 laps), CONST and GP+CONST.
# The planar study's defaults (planar_table1.yaml) with one change, a state-feedback policy
# qdd_d = qdd_ref + kp (q_ref - q) + kd (qdot_ref - qdot) as in Algorithm 1 line 1: without it
# (kp = kd = 0) nothing pulls a position or velocity error back, and the error grows without bound.
# kp = 4 1/s^2, kd = 4 1/s: critically damped (kd = 2 sqrt(kp)) at 2 rad/s (0.32 Hz), far below the
# 100 Hz tick and soft enough that the estimator's velocity noise adds little to qdd_d (kd * 1.4e-2 m/s
# = 0.06 m/s^2 at noise 1e-4). docs/results.md ("Long runs") has the measured error per tenth of the run.
name: planar_soak
scenario: planar
duration_sec: 3600.0
control_period_sec: 0.01
learning_rate: 0.5
noise_std: 1.0e-4
seed: 1
policy:
  kp: 4.0
  kd: 4.0
sweep:
  variant: [CONST, GP+CONST]
