# World for the end-stop homing tests: the sim robot alone (no patient: the board is
# commissioning), its end stops 3 deg beyond the hard limits of boards/sim/board.yaml (the
# nominal world's), incremental encoders counting from arbitrary power-up values, no joint
# sensors (the board has none). Schema: sim/README.md, "World files".
description: robot alone, stops 3 deg beyond the hard limits, counters from arbitrary values
robot: ../../../boards/sim/robot.yaml

end_stops:
  hip:   {min_deg: -108, max_deg: 8,   stiffness_Nm_rad: 3000, damping_Nm_s_rad: 30}
  knee:  {min_deg: -128, max_deg: 10,  stiffness_Nm_rad: 3000, damping_Nm_s_rad: 30}
  ankle: {min_deg: 52,   max_deg: 128, stiffness_Nm_rad: 3000, damping_Nm_s_rad: 30}

thermal:
  defaults: {ambient_C: 25, initial_C: 25, thermal_resistance_K_W: 3.0, time_constant_s: 60,
             resistance_ref_C: 25}

joint_sensors:
  defaults: {present: false}

encoders: {start_counts: [123456, -987654, 2147480000]}

start_q_deg: [-90, 0, 90]
noise_seed: 1
