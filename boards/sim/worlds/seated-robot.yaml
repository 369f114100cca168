# World "seated-robot": what the plant backend simulates for board sim-seated
# (boards/sim/seated.yaml; schema: sim/README.md, "World files"). The robot alone, seated on a
# forward-sloping (perching) seat. Model angles (sim/ convention) in degrees, seated: hip q1 = hip
# flexion - 90, knee q2 = -knee flexion, ankle q3 = 90 + dorsiflexion.
description: robot alone, seated, the thigh's seat as the hip's lower stop
robot: ../robot.yaml        # relative to this file: the true robot is the described one

# The hip's lower stop is the seat: the thigh rests on it at q1 = -50 (hip flexion 40, a
# perching seat sloping 50 deg forward), as stiff as the robot's stops (the leg's ~12 N m of
# gravity at the hip press it in by 0.24 deg). The other stops 3 deg beyond the seated board's hard limits
# (hip max 10, knee -125..7, ankle 35..125).
end_stops:
  hip:   {min_deg: -50,  max_deg: 13,  stiffness_Nm_rad: 3000, damping_Nm_s_rad: 30}
  knee:  {min_deg: -128, max_deg: 10,  stiffness_Nm_rad: 3000, damping_Nm_s_rad: 30}
  ankle: {min_deg: 32,   max_deg: 128, stiffness_Nm_rad: 3000, damping_Nm_s_rad: 30}

# The same motors and sensors as the nominal world.
thermal:
  defaults: {ambient_C: 25, initial_C: 25, thermal_resistance_K_W: 3.0, time_constant_s: 60,
             resistance_ref_C: 25}
joint_sensors:
  defaults: {bits: 14, zero_offset_counts: 0, direction: 1, offset_error_deg: 0, noise_deg: 0,
             period_s: 0.005}
encoders: {start_counts: [0, 0, 0]}

# Sitting as the session leaves it: the thigh on the seat, the shank hanging, the foot flat.
start_q_deg: [-50, -40, 90]
noise_seed: 1
