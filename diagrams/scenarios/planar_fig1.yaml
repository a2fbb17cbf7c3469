# Fig. 1: NONE, CONST and GP+CONST runs with CSV logs (desired vs no-feedback trajectory).
# The desired figure eight, and the trajectory that inverse-dynamics control with
# the wrong model (M_hat = 2.5 I for the true 5 I, friction unknown) produces without feedback terms.
# Writes one CSV log per run; scripts/plot_planar.py draws Fig. 1 from the NONE run.
name: planar_fig1
scenario: planar
noise_std: 1.0e-5
learning_rate: 0.5
log_csv: true
sweep:
  variant: [NONE, CONST, GP+CONST]
