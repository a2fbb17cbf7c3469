# One GP+CONST run of the planar study at noise 1e-4 and learning rate 0.1, with its CSV log.
name: planar_single
scenario: planar
variant: GP+CONST
noise_std: 1.0e-4
learning_rate: 0.1
log_csv: true
