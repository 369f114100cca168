# A tall, heavy adult man (about the 97th percentile of stature).
# Schema: firmware/README.md, "Patient profile". ANATOMICAL degrees.
name: tall-male
height_m: 1.95
mass_kg: 105
sex: male
side: right
hip:   {rom_deg: {min: -10, max: 90},  velocity_max_deg_s: 200}
knee:  {rom_deg: {min: -2,  max: 120}, velocity_max_deg_s: 200}
ankle: {rom_deg: {min: -50, max: 20},  velocity_max_deg_s: 200}
