# Continuous passive motion of the knee: 0 -> 60 deg flexion -> 0 at 30 deg/s (mean sweep speed).
name: cpm-knee
description: knee flexion 0 to 60 deg and back at 30 deg/s; hip and ankle hold their pose
type: cpm
joint: knee
from_deg: 0
to_deg: 60
speed_deg_s: 30
repetitions: 1
hold_s: 0.5
