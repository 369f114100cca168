# Continuous passive motion of the ankle: plantarflexion 20 deg to dorsiflexion 15 deg.
name: cpm-ankle
description: ankle -20 deg (plantarflexion) to +15 deg (dorsiflexion) at 10 deg/s, five repetitions
type: cpm
joint: ankle
from_deg: -20
to_deg: 15
speed_deg_s: 10
repetitions: 5
hold_s: 1.0
