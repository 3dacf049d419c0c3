# The thesis's final pole-placement design (Ts = 0.3 s, Mp = 1 %; SPEC.md: K = pinv(b)·[ωn², 2ζωn]
# on the model as published, θ in degrees), in the plain firmware-design format, with the thesis's
# limits, 10 ms loop, 5 s ESC arming and 60 s reference schedule (the default when `schedule` is
# omitted). `make firmware` builds it; `quadlab pil` runs it against the plant below.
# The gains here are the design's result copied from SPEC.md's recomputation, for runs without the
# study; `make firmware` generates from examples/rig-1dof/study.yaml, which computes them.
design:
  sample_time_s: 0.01
  gain_unit: us_per_deg
  gain_matrix: [[1.796473, 0.183891], [-2.084943, -0.213420]]
  reference_gain: [1.796473, -2.084943]
  base_signal_us: [1300, 1300]
  saturation_us: [1200, 1400]
  filter_alpha: 0.98
  arm_time_s: 5
  arm_pulse_us: 1000
  serial_baud: 250000
plant:
  A: [[0, 1], [0, 0]]
  B: [[0, 0], [61.78827, -71.70997]]
  angle_unit: deg
  base_signal_us: [1300, 1300]
