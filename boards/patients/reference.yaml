# The reference patient: the default profile when llrr-firmware gets no --patient.
# An adult male of de Leva's (1996) reference stature and mass, rounded (1.741 m, 73.0 kg:
# /work/shared/REFERENCES.md section 1), the same as the simulated worlds' default patient,
# with a therapist's range of motion inside normal values (REFERENCES.md section 2: Merck,
# VA) that every shipped board can reach, and speed caps at the boards' own velocity limit.
# Schema: firmware/README.md, "Patient profile". Angles are ANATOMICAL degrees: hip
# flexion +, knee flexion +, ankle dorsiflexion + (plantarflexion -).
# The ankle's range reaches 50 deg of plantarflexion (Merck 0-50): standing or seated, the
# relaxed foot hangs near there whenever its drive lets go (the end of a session, a cut), and
# the session ends with the foot there (firmware/safety/README.md, "Ending a session").
name: reference
height_m: 1.75
mass_kg: 75
sex: male              # female | male: selects de Leva's segment table
side: right            # left | right: the leg strapped to the robot
hip:   {rom_deg: {min: -10, max: 90},  velocity_max_deg_s: 250}
knee:  {rom_deg: {min: -2,  max: 120}, velocity_max_deg_s: 250}
ankle: {rom_deg: {min: -50, max: 20},  velocity_max_deg_s: 250}
