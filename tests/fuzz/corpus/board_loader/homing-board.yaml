# Fuzz seed: tests/closed_loop/homing/board.yaml (the sim board without joint sensors, with a
# homing: section), the robot named as the fuzz target writes it. The loader does not read
# the world.
board: sim-homing
robot: robot.yaml
posture: standing
supply_V: 24

loop:
  rate_hz: 1000
  max_consecutive_overruns: 5

backend:
  type: plant
  plant:
    dt_s: 0.0001
    enable_delay_s: 0.002
    drive_trip_current_A: 24
    world: robot-alone.yaml

encoders:
  counts_per_motor_rev: 4096
  zero_offset_counts: [0, 0, 0]
  direction: [1, 1, 1]
  absolute: false

commissioning: true

# The stops of the robot's drawing (the world's, 3 deg beyond the hard limits). The stop of
# each joint is the one nearest the hanging leg (least gravity at contact); thresholds above
# the free-motion load near the stop (gravity of the links below + 0.9 N m breakaway friction,
# robot alone, distal joints parked): ankle 1.3 N m (0.9 A), knee 3.9 N m (2.6 A, hip up to 10
# deg off hanging), hip 9.5 N m (6.3 A, knee parked straight). 1.52 N m per A at each joint.
homing:
  hip:   {stop: min, stop_deg: -108, current_threshold_A: 8, current_cap_A: 12}
  knee:  {stop: max, stop_deg: 10,   current_threshold_A: 4, current_cap_A: 6}
  ankle: {stop: max, stop_deg: 128,  current_threshold_A: 2, current_cap_A: 3}

current_sensor:
  resolution_A: 0.01

estimator:
  velocity_bandwidth_Hz: 50
  velocity_damping: 1.0

limits:
  hip:   {soft_min_deg: -100, soft_max_deg: 0,   hard_min_deg: -105, hard_max_deg: 5,
          velocity_max_deg_s: 250, current_max_A: 19, tracking_error_max_deg: 5}
  knee:  {soft_min_deg: -120, soft_max_deg: 2,   hard_min_deg: -125, hard_max_deg: 7,
          velocity_max_deg_s: 250, current_max_A: 15, tracking_error_max_deg: 5}
  ankle: {soft_min_deg: 60,   soft_max_deg: 120, hard_min_deg: 55,   hard_max_deg: 125,
          velocity_max_deg_s: 250, current_max_A: 10, tracking_error_max_deg: 5}
  frozen_encoder_cycles: 20
  frozen_min_ref_speed_deg_s: 5
  stale_timeout_ms: 3
  enable_timeout_ms: 200
  stop_time_s: 0.35

controller:
  type: computed-torque

telemetry:
  ring_capacity: 8192
