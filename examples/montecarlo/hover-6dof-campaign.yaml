# Monte Carlo robustness campaign of the hover-6dof study (thesis 001): the study file of
# examples/hover-6dof/study.yaml with an uncertainty: section (at the end; docs/montecarlo.md).
# Run:  quadlab montecarlo examples/montecarlo/hover-6dof-campaign.yaml --runs 200 --seed 1 --out out/montecarlo
# The controller is designed once on the nominal vehicle below (the redesign: section's loops,
# uncertainty.design); every run perturbs the plant.
# Every other key is documented in docs/study-hover-6dof.md. SI units unless the key says otherwise.
study: hover-6dof
description: Thesis 001 (Table 4.1 vehicle, the script's Bryson weights), z down (NED)

vehicle:                     # Table 4.1 and the script in the Anexos
  mass_kg: 1.03
  gravity: 9.81              # m/s²
  arm_length_m: 0.26         # l
  Ixx_kg_m2: 0.01683
  Iyy_kg_m2: 0.01638         # the script's value (Table 4.1 prints 16.83e-3; only 0.01638 reproduces the gains)
  Izz_kg_m2: 0.02834
  frame: z-down              # world NED, body FRD (docs/conventions.md); the only frame supported
  kinematics: small-angle    # thesis: [φ̇ θ̇ ψ̇] = [p q r]; or full-euler (eq. 2.17 corrected)

rotors:
  Kf: 1.4351e-5              # thrust coefficient [N/(rad/s)²], F = Kf Ω²
  Km: 2.4086e-7              # moment coefficient [N·m/(rad/s)²]
  Jr_kg_m2: 5.0e-5           # rotor + shaft + propeller inertia
  gyro_speed_rad_s: 250      # Ω of the gyroscopic term Jr·Ω (Table 4.1; hover needs 419.5 rad/s)
  min_speed_rad_s: 0
  max_speed_rad_s: 750       # saturation of the allocation (must exceed the hover speed)
  motor_time_constant_s: 0   # first-order motor lag; 0 = instantaneous, as the thesis

# Bryson's rule, Q = diag(1/max_states²), R = diag(1/max_inputs²), exactly as the script writes
# them (the script's expression in the comment), in SI units of each state.
loops:
  attitude:                  # states vx vy φ θ ψ p q r dφ dθ dψ; inputs L M N
    max_states: [2.7777777777777777,  # 10/3.6 m/s
                 2.7777777777777777,  # 10/3.6 m/s
                 0.17453292519943295, # pi*10/180 rad
                 0.17453292519943295, # pi*10/180 rad
                 6.283185307179586,   # pi*360/180 rad
                 3.141592653589793,   # pi rad/s
                 3.141592653589793,   # pi rad/s
                 3.141592653589793,   # pi rad/s
                 0.017453292519943295, # pi*10*0.1/180 rad·s
                 0.017453292519943295, # pi*10*0.1/180 rad·s
                 0.6283185307179586]   # pi*360*0.1/180 rad·s (eq. 3.42's 3282.8 does not reproduce the thesis)
    max_inputs: [2, 10, 1]   # N·m
  altitude:                  # states z vz dz; input U1
    max_states: [1000, 2.7777777777777777, 0.1]   # 1000 m, 10/3.6 m/s, 1*0.1 m·s
    max_inputs: [10]         # N
  xy:                        # states x y vx vy dx dy (eq. 3.53 names vx, vy φ, θ); inputs φ θ
    max_states: [100, 100, 0.17453292519943295, 0.17453292519943295, 0.01, 0.01]
    max_inputs: [10, 10]     # rad (as the script)

# Table 3.1 asks overshoot ≤ 5 % in every channel; the thesis's loops above give 6.78 % in z (and
# the cascade redesign started from the thesis's XY maxima gives 5.3–7.2 % in x, y whatever the
# bandwidth ratio). The redesigned loops (used by the x/y scenarios on the nonlinear plant and by
# the trajectories) change only these maxima; results.redesign and requirements show the effect.
redesign:
  altitude:                  # z vz dz: climb rate weighted more (1 m/s, was 10/3.6), integral less (0.2 m·s, was 0.1)
    max_states: [1000, 1.0, 0.2]
    max_inputs: [10]
  xy:                        # x y vx vy dx dy: integral weight lowered (dx, dy 0.05 m·s, was 0.01); R scaled by ρ (cascade)
    max_states: [100, 100, 0.17453292519943295, 0.17453292519943295, 0.05, 0.05]
    max_inputs: [10, 10]

simulation:
  dt_s: 0.001                # RK4 step and control period of the nonlinear runs

scenarios:
  channels: [phi, theta, psi, x, y, z]
  step_duration_s: 10
  ramp_duration_s: 20
  ramp_lag_time_s: 12        # φ and θ lags grow slowly; the thesis's 0.21/0.19 match t ≈ 12 s
  sine_omega_rad_s: 1
  sine_periods: 20
  nonlinear_angle_amplitude_deg: 5.7295779513   # 0.1 rad: step size, ramp slope per s, sine amplitude
  nonlinear_position_amplitude_m: 1

requirements:                # Table 3.1
  rise_time_definition: 10-90   # or 0-100 (Table 4.2's definition)
  phi:   {max_overshoot_percent: 5, max_rise_time_s: 2}
  theta: {max_overshoot_percent: 5, max_rise_time_s: 2}
  psi:   {max_overshoot_percent: 5, max_rise_time_s: 4}
  x:     {max_overshoot_percent: 5, max_rise_time_s: 2}
  y:     {max_overshoot_percent: 5, max_rise_time_s: 2}
  z:     {max_overshoot_percent: 5, max_rise_time_s: 4}

cascade:
  bandwidth_ratio: 5         # attitude (φ) bandwidth / XY bandwidth of the redesigned outer loop

trajectories:                # eqs. 4.1–4.3 on the nonlinear plant, designed cascade
  names: [circle, helix, complex-helix]
  circle_duration_s: 120
  helix_duration_s: 120
  complex_helix_duration_s: 250
  circle_climb_rate_m_s: 20  # eq. 4.1 prints z = −20t (sic)
  saturate_rotors: true
  trace_every: 100           # CSV trace every 100 steps (0.1 s)

validity:                    # step amplitude sweep, linear vs nonlinear closed loop
  angles_deg: [1, 5, 10, 20, 30, 45, 60]
  positions_m: [0.1, 0.5, 1, 2, 5, 10]

uncertainty:                 # docs/montecarlo.md; values in the unit of each key
  parameters:
    mass_kg:   {dist: normal, sigma_rel: 0.05}        # payload/battery: σ = 5 % of 1.03 kg
    Ixx_kg_m2: {dist: uniform, rel: 0.15}             # nominal · [0.85, 1.15]
    Iyy_kg_m2: {dist: uniform, rel: 0.15}
    Izz_kg_m2: {dist: uniform, rel: 0.15}
    Kf:        {dist: normal, sigma_rel: 0.05}        # thrust slope, each rotor independently
    thrust_offset_N: {dist: uniform, min: -0.05, max: 0.05}   # each rotor
    motor_time_constant_s: {dist: uniform, min: 0.0, max: 0.03}
  sensor_noise:              # white, added to what the controller measures at each step
    position_m: 0.002
    velocity_m_s: 0.005
    angle_rad: 0.001
    rate_rad_s: 0.005
  scenarios:
    steps: [phi, psi, x, z]  # steps of the study's nonlinear amplitudes (0.1 rad, 1 m)
    step_duration_s: 6
    tracking: helix          # eq. 4.2 through the designed cascade
    tracking_duration_s: 20
  stability: {max_angle_deg: 60, max_final_error: 0.2}
  saturate_rotors: true
  worst_case_metric: tracking_helix.rms_error_m
  design: redesign           # the redesign above (meets Table 3.1; the default), or thesis for the thesis's loops
