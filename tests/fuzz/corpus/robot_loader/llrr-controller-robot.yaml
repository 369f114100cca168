# Robot description for board "llrr-controller": the 3-DOF leg of Gam et al., Table 2.
# Schema: sim/README.md. SI units; joint order hip (thigh), knee (shank), ankle (foot).
links:
  hip:   {mass_kg: 3.2,  length_m: 0.40, com_m: 0.200}
  knee:  {mass_kg: 3.1,  length_m: 0.48, com_m: 0.240}
  ankle: {mass_kg: 0.25, length_m: 0.33, com_m: 0.165}
drives:
  defaults:
    static_friction_Nm: 0.9
    coulomb_friction_Nm: 0.8
    viscous_friction_Nm_s: 1.2
    torque_constant_Nm_A: 0.08     # Km, as given (an ideal SI motor would have Km = Ke)
    back_emf_V_s: 0.287            # Ke, V per rad/s of the rotor
    inductance_H: 0.0026
    resistance_Ohm: 1.2
    rotor_inertia_kg_m2: 0.000025
    gear_ratio: 19
  hip: {}
  knee: {}
  ankle: {}
gravity_m_s2: [0.0, -9.81]
stiction_velocity_band_rad_s: 0.01
