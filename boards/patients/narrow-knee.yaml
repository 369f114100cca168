# After a knee operation: the therapist allows the knee 10 to 50 deg of flexion only, at
# 40 deg/s at most. cpm-knee (0 -> 60 deg) does not fit it and is refused before anything
# moves; an exercise inside 10..50 deg runs. ANATOMICAL degrees.
name: narrow-knee
height_m: 1.70
mass_kg: 70
sex: female
side: right
hip:   {rom_deg: {min: -10, max: 90},  velocity_max_deg_s: 250}
knee:  {rom_deg: {min: 10,  max: 50},  velocity_max_deg_s: 40}
ankle: {rom_deg: {min: -50, max: 20},  velocity_max_deg_s: 250}
