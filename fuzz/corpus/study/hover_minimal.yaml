study: hover-6dof
vehicle: {mass_kg: "1030 g", arm_length_m: "26 cm", Ixx_kg_m2: 0.01683, Iyy_kg_m2: 0.01638, Izz_kg_m2: 0.02834}
rotors: {Kf: 1.4351e-5, Km: 2.4086e-7, max_speed_rad_s: "7200 rpm"}
loops:
  attitude: {max_states: [2.8, 2.8, 0.17, 0.17, 6.3, 3.1, 3.1, 3.1, 0.017, 0.017, 0.63], max_inputs: [2, 10, 1]}
  altitude: {max_states: [1000, 2.8, 0.1], max_inputs: [10]}
  xy: {max_states: [100, 100, 0.17, 0.17, 0.01, 0.01], max_inputs: [10, 10]}
scenarios: {channels: [phi, z], sine_periods: 6}
trajectories: {names: [circle], trace_every: 10}
validity: {angles_deg: [1, 5], positions_m: [0.5]}
