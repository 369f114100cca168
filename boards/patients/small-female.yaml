# A small adult woman (about the 5th percentile of stature), a stiff hip and slower caps.
# Schema: firmware/README.md, "Patient profile". ANATOMICAL degrees.
name: small-female
height_m: 1.52
mass_kg: 48
sex: female
side: left
hip:   {rom_deg: {min: -5,  max: 80},  velocity_max_deg_s: 150}
knee:  {rom_deg: {min: -2,  max: 110}, velocity_max_deg_s: 150}
ankle: {rom_deg: {min: -50, max: 15},  velocity_max_deg_s: 100}
