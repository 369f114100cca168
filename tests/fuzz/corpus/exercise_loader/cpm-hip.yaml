# Continuous passive motion of the hip with the knee slightly flexed and the ankle neutral.
name: cpm-hip
description: hip flexion 0 to 30 deg and back at 10 deg/s, knee at 10 deg, three repetitions
type: cpm
joint: hip
from_deg: 0
to_deg: 30
speed_deg_s: 10
repetitions: 3
hold_s: 1.0
hold_pose_deg: {knee: 10, ankle: 0}
