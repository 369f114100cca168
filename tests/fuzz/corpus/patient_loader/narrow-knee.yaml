# After a knee operation: the therapist allows the knee 10 to 50 deg of flexion only, at
# 40 deg/s at most. cpm-knee (0 -> 60 deg) does not fit it and is refused before anything
# moves; an exercise inside 10..50 deg runs. ANATOMICAL degrees. At low guidance (impedance
# controller) the healing knee may stray at most 10 deg from the exercise's path, not the
# board's 30 (tracking_corridor_deg: firmware/README.md, "Patient profile").
name: narrow-knee
height_m: 1.70
mass_kg: 70
sex: female
side: right
hip:   {rom_deg: {min: -10, max: 90},  velocity_max_deg_s: 250}
knee:  {rom_deg: {min: 10,  max: 50},  velocity_max_deg_s: 40, tracking_corridor_deg: 10}
ankle: {rom_deg: {min: -50, max: 20},  velocity_max_deg_s: 250}
