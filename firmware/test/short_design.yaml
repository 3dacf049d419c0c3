# A firmware design for the tests (ctest: firmware_build, quadlab_pil_tests): the thesis's
# pole-placement design for Ts = 0.3 s, Mp = 1 % (SPEC.md, K = pinv(b)·[ωn², 2ζωn]) on the model
# as published (θ in degrees), with a short schedule and a short arming time so that a PIL run of
# a few simulated seconds covers a whole 25° step. This is test input for the generator and the
# PIL harness; the rig study (examples/rig-1dof/study.yaml) computes its gains from the design.
design:
  sample_time_s: 0.01
  gain_unit: us_per_deg
  gain_matrix: [[1.796473, 0.183891], [-2.084943, -0.213420]]
  reference_gain: [1.796473, -2.084943]
  base_signal_us: [1300, 1300]
  saturation_us: [1200, 1400]
  filter_alpha: 0.98
  arm_time_s: 0.2
  arm_pulse_us: 1000
  serial_baud: 250000
  schedule:
    - {until_s: 0.5, reference_deg: 0}
    - {until_s: 3.0, reference_deg: 25}
    - {until_s: 5.0, reference_deg: 0}
plant:
  A: [[0, 1], [0, 0]]
  B: [[0, 0], [61.78827, -71.70997]]
  angle_unit: deg
  base_signal_us: [1300, 1300]
