# World "hot-motors": what the plant backend and the drive emulator simulate for board sim
# (schema: sim/README.md, "World files"). The controller never reads this file: it uses the
# board's robot.yaml plus the patient profile. Model angles (sim/ convention) in degrees,
# standing: hip q1 = hip flexion - 90, knee q2 = -knee flexion, ankle q3 = 90 + dorsiflexion.
# Differs from nominal.yaml in the drives: every winding's resistance is 30 % above the
# robot description and its back-EMF constant 10 % below, the state of a motor run hot for
# a long time (copper: +30 % is 0.3 / 0.0039 = 77 K above the reference temperature; NdFeB
# magnets lose about 0.12 %/K, so ~ -9 % flux). This world sets Ke -10 %; the torque
# constant, which the same flux sets, is left as described (torque_constant_scale would
# make the world harsher). The thermal model runs on top of these resistances.
description: winding resistance +30 %, back-EMF constant -10 %
robot:
  file: ../robot.yaml
  drives:
    defaults: {resistance_scale: 1.3, back_emf_scale: 0.9}

# The reference patient: 1.75 m, 75 kg, male (de Leva 1996 segments, sim/anthropometry).
patient:
  present: true
  height_m: 1.75
  mass_kg: 75
  sex: male
  leg_mass_scale: 1.0
  # Passive range of motion: the healthy adult means of Soucie 2011 (CDC, men 20-44):
  # hip extension 17, flexion 130; knee flexion 138 (5 deg past straight, between the CDC
  # 1 and AAOS 10); ankle dorsiflexion 13, plantarflexion 55. The edge torques (3-5 N m at
  # the ROM end) and e-fold widths (5-8 deg) keep it small at the standing neutral (hip
  # 0.6, knee 1.1, ankle 0.2 N m: the order of the drives' 0.9 N m breakaway friction),
  # negligible in mid-range and steep at the ends (x55 four widths beyond).
  passive:
    hip:   {rom_min_deg: -107, rom_max_deg: 40,  edge_torque_Nm: 5, edge_width_deg: 8, damping_Nm_s_rad: 0.5}
    knee:  {rom_min_deg: -138, rom_max_deg: 5,   edge_torque_Nm: 3, edge_width_deg: 5, damping_Nm_s_rad: 0.3}
    ankle: {rom_min_deg: 35,   rom_max_deg: 103, edge_torque_Nm: 3, edge_width_deg: 5, damping_Nm_s_rad: 0.1}

# 3 deg beyond each hard limit of boards/sim/board.yaml (hip -105..5, knee -125..7, ankle
# 35..125, wide enough for the relaxed foot's passive hang). 3000 N m/rad stops a runaway at 24 V stall torque (~29 N m) within 0.6 deg;
# 30 N m s/rad damps the knee's contact oscillation (10 Hz with the leg) to zeta ~0.3.
end_stops:
  hip:   {min_deg: -108, max_deg: 8,   stiffness_Nm_rad: 3000, damping_Nm_s_rad: 30}
  knee:  {min_deg: -128, max_deg: 10,  stiffness_Nm_rad: 3000, damping_Nm_s_rad: 30}
  ankle: {min_deg: 32,   max_deg: 128, stiffness_Nm_rad: 3000, damping_Nm_s_rad: 30}

# One node per winding. R_th = 3.0 K/W is the total winding-to-ambient resistance of the
# two-node fit of the Open Source Leg thermal model (1.07 winding-case + 1.94 case-ambient);
# tau = 60 s gives C = tau / R_th = 20 J/K, close to that fit's winding capacity (16.3 J/K),
# so the first minutes heat as fast as the winding alone would (conservative).
thermal:
  defaults: {ambient_C: 25, initial_C: 25, thermal_resistance_K_W: 3.0, time_constant_s: 60,
             resistance_ref_C: 25}

# A 14-bit magnetic encoder on each gearbox output, mounted so that it reads 0 at model
# angle 0 and counts with q; no offset error, no noise in this world. Sampled every 5 ms.
joint_sensors:
  defaults: {bits: 14, zero_offset_counts: 0, direction: 1, offset_error_deg: 0, noise_deg: 0,
             period_s: 0.005}

# Incremental motor encoders: the drives' counters read 0 at power-up, wherever the leg is.
encoders: {start_counts: [0, 0, 0]}

start_q_deg: [-90, 0, 90]   # the standing neutral: leg hanging, foot at a right angle
noise_seed: 1
