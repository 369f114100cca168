# Board: the LLRR controller itself, three motor drives on can0 (CAN details: can.yaml,
# llrr.dbc). Real time: SCHED_FIFO, memory locked, loop pinned to CPU 1.
# Schema: firmware/README.md. Angles are MODEL angles (sim/ convention), degrees in this file.
board: llrr-controller
robot: robot.yaml          # relative to this file; the robot description (sim/README.md)
posture: standing          # how the robot is installed: supine | seated | standing
supply_V: 24

loop:
  rate_hz: 1000
  max_consecutive_overruns: 5   # N overruns in a row is a fault (kOverruns)
  realtime: true
  fifo_priority: 80
  cpu: 1

backend:
  type: socketcan
  socketcan:                    # read by the SocketCAN backend's own loader
    iface: can0
    can: can.yaml

encoders:
  counts_per_motor_rev: 4096    # quadrature counts (4 x 1024 lines) on the motor shaft
  zero_offset_counts: [0, 0, 0]
  direction: [1, 1, 1]

current_sensor:
  resolution_A: 0.01

estimator:
  velocity_bandwidth_Hz: 50
  velocity_damping: 1.0

# Standing model angles: hip q1 = hip flexion - 90, knee q2 = -knee flexion, ankle q3 = 90 + dorsiflexion.
limits:
  hip:   {soft_min_deg: -100, soft_max_deg: 0,   hard_min_deg: -105, hard_max_deg: 5,
          velocity_max_deg_s: 250, current_max_A: 22, tracking_error_max_deg: 5}
  knee:  {soft_min_deg: -120, soft_max_deg: 2,   hard_min_deg: -125, hard_max_deg: 7,
          velocity_max_deg_s: 250, current_max_A: 15, tracking_error_max_deg: 5}
  ankle: {soft_min_deg: 60,   soft_max_deg: 120, hard_min_deg: 55,   hard_max_deg: 125,
          velocity_max_deg_s: 250, current_max_A: 10, tracking_error_max_deg: 5}
  # Counts unchanged this long while the reference moves AND the motor's back-EMF says the
  # joint moved: a dead encoder (stiction alone does not trip it; firmware/safety/README.md).
  frozen_encoder_cycles: 20
  frozen_min_ref_speed_deg_s: 5
  stale_timeout_ms: 3
  enable_timeout_ms: 200
  stop_time_s: 0.3

controller:
  type: computed-torque

telemetry:
  ring_capacity: 8192
