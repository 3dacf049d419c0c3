# The 1-DOF quadrotor rig of thesis 000, end to end. Every field: docs/study-rig-1dof.md.
# Run:  quadlab run examples/rig-1dof/study.yaml --out out/rig-1dof
study: rig-1dof
title: 1-DOF quadrotor rig (thesis 000)

rig:
  arm_length_m: 0.21        # l, pivot to motor axis
  body_mass_kg: 0.352       # m, central structure (solid sphere, eq. 2.29)
  body_radius_m: 0.235      # R
  motor_mass_kg: 0.067      # M, each motor (point mass)

motors:                     # thrust-stand data (Quadros 5 and 6), one CSV per motor
  motor4:                   # raises the angle
    data: ../../../examples/rig-1dof/thrust_motor4.csv
    signal_column: signal_us
    thrust_column: thrust_mN
    thrust_unit: mN         # the thesis labels these N; they are grams x 9.81 = mN
  motor2:                   # lowers the angle
    data: ../../../examples/rig-1dof/thrust_motor2.csv
    signal_column: signal_us
    thrust_column: thrust_mN
    thrust_unit: mN

actuation:
  base_signal_us: 1300
  min_signal_us: 1200
  max_signal_us: 1400

design:
  settling_time_s: 0.3
  overshoot_percent: 1

discretization:
  sample_times_s: [0.005, 0.01, 0.1]
  methods: [tustin, zoh]
  step_deg: 25
  horizon_s: 2

controller:
  sample_time_s: 0.01       # the firmware's 10 ms loop
  printed_laws:
    - name: appendix_b_printed
      description: >-
        The final law printed in Appendix B, typos included: PWM_2's rate gain 0.7506 (should be
        0.12805) and reference gain -1.4657 (should be -0.75058) for the Ts = 0.5 s, Mp = 1 % design.
      K: [[0.6467, 0.1103], [-0.7506, -0.7506]]
      k_r: [0.6467, -1.4657]
      intended_settling_time_s: 0.5
      intended_overshoot_percent: 1

simulation:
  plant_step_s: 0.001       # RK4 step of the continuous rig between controller samples
  effects:                  # every effect of the rig as it runs, each switchable
    affine_thrust: true     # fitted curves with their intercepts: torque imbalance at the base
    motor_lag: true
    friction: true
    pwm_quantization: true  # Servo::write(int) truncates the float command to whole us
    computation_delay: true # command applied one sample late
    saturation: true
    imu: true               # MPU6050 noise, bias, LSB quantization, complementary filter
  motor_time_constant_s: 0.05
  viscous_friction_N_m_s_per_rad: 0.002
  imu:
    accel_noise_g: 0.02
    accel_bias_g: 0.0
    gyro_noise_deg_s: 0.1
    gyro_bias_deg_s: 0.5
    quantize: true
    gyro_weight: 0.98
    seed: 1
  scenarios:
    - name: step_25deg
      reference: {type: step, amplitude_deg: 25, time_s: 0}
      duration_s: 5
    - name: impulse_25deg
      reference: {type: impulse, amplitude_deg: 25, time_s: 0.2}
      duration_s: 5
    - name: firmware_schedule
      reference: {type: schedule, amplitude_deg: 25}
      duration_s: 2
    - name: manual_disturbances   # thesis Figure 17: pushes at zero reference
      reference: {type: step, amplitude_deg: 0}
      duration_s: 2
      disturbances:
        - {start_s: 2, duration_s: 0.2, torque_N_m: 0.05}
        - {start_s: 6, duration_s: 0.2, torque_N_m: -0.05}

comparison:                 # every law on the same simulated rig (all effects of `simulation`)
  step_deg: 25
  step_time_s: 3            # after 3 s at zero reference (the offset has settled)
  duration_s: 1
  lqr:                      # on the physical plant in deg; diagonal weights (Bryson-style)
    Q: [0.25, 0.0004]       # 1/(2 deg)^2, 1/(50 deg/s)^2
    R: [0.0001, 0.0001]     # 1/(100 us)^2
  lqi:                      # states [angle, rate, integral of (r - angle)]
    Q: [[0.04, 0], [0, 0.0004]] # 1/(5 deg)^2, 1/(50 deg/s)^2, 1/(2 deg s)^2
    R: [0.0001, 0.0001]
  lqi_search:               # LQI weightings tried against the specs on the rig (results: spec_check)
    angle_max_deg: [0.5, 1, 2, 5]
    rate_max_deg_s: [10, 20, 50, 100]
    integral_max_deg_s: [0.02, 0.05, 0.1, 0.2, 0.5, 1, 2]
  pid: {kp: 3.5, ki: 0.001, kd: 2.3}   # the firmware's commented-out PID

experiment:                 # what the thesis measured (Quadro 7, section 4.8)
  settling_time_s: 1.36
  peak_time_s: 0.61
  overshoot_percent: 50.0456
  offset_deg: 5
  fit_percent: 61.75

