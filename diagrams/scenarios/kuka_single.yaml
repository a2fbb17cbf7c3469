# One GP+CONST run of the KUKA LWR 4+ study: policy I at learning rate 0.01, 20 s at 1 kHz.
name: kuka_single
scenario: kuka
policy: 1
variant: GP+CONST
learning_rate: 0.01
duration_sec: 20.0
model:
  urdf: kuka_lwr4_fitted  # the fitted baseline (plants/models/kuka_lwr4_fitted.urdf)
