# World "supine-robot": what the plant backend simulates for board sim-supine
# (boards/sim/supine.yaml; schema: sim/README.md, "World files"). The robot alone, lying: the
# paper's drives cannot hold a patient's leg horizontal (the hip needs ~18 A of its 20 A stall
# current for the robot's own links), so that board is a commissioning board and this world
# has no patient. Model angles (sim/ convention) in degrees, supine: hip q1 = hip flexion,
# knee q2 = -knee flexion, ankle q3 = 90 + dorsiflexion.
description: robot alone, lying, stops 3 deg beyond the supine board's hard limits
robot: ../robot.yaml        # relative to this file: the true robot is the described one

# 3 deg beyond each hard limit of boards/sim/supine.yaml (hip -15..105, knee -125..7, ankle
# 35..125), as stiff as the nominal world's.
end_stops:
  hip:   {min_deg: -18,  max_deg: 108, stiffness_Nm_rad: 3000, damping_Nm_s_rad: 30}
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

# No start_q_deg: the plant starts at the board's posture neutral (lying, leg straight).
noise_seed: 1
