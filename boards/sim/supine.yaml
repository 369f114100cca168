# Board: the in-process simulator. The controller runs against sim::Plant through the plant
# backend, in virtual time (lockstep, deterministic, faster than real time).
# Supine: the leg lies along the base x axis, so the hip holds the whole straight leg against
# gravity (~18 A of the 20 A the motor draws stalled at 24 V): fine for CPM of the knee, but
# the hip has no voltage left to lift the leg for gait; board.yaml (standing) is the default.
# Schema: firmware/README.md. Angles are MODEL angles (sim/ convention), degrees in this file.
board: sim-supine
robot: robot.yaml          # relative to this file; the robot description (sim/README.md)
posture: supine            # supine | seated | standing (firmware/exercise/posture.h)
supply_V: 24

loop:
  rate_hz: 1000
  max_consecutive_overruns: 5   # N overruns in a row is a fault (kOverruns)
  realtime: false               # --realtime switches to the monotonic clock
  fifo_priority: 80
  cpu: -1

backend:
  type: plant
  plant:
    dt_s: 0.0001                # RK4 step of the plant
    enable_delay_s: 0.002       # drive: enable request -> bridge on (the limb sags meanwhile)
    drive_trip_current_A: 24    # drive's own overcurrent trip (above the firmware limits)
    current_noise_A: 0.0        # std dev of the simulated sensor noise
    noise_seed: 1
    # initial_q_deg: [0, 0, 90] # default: the posture's anatomical neutral

encoders:
  counts_per_motor_rev: 4096    # quadrature counts (4 x 1024 lines) on the motor shaft
  zero_offset_counts: [0, 0, 0]
  direction: [1, 1, 1]

current_sensor:
  resolution_A: 0.01

estimator:
  velocity_bandwidth_Hz: 50
  velocity_damping: 1.0

# Supine model angles: hip q1 = hip flexion, knee q2 = -knee flexion, ankle q3 = 90 + dorsiflexion.
limits:
  hip:   {soft_min_deg: -10,  soft_max_deg: 100, hard_min_deg: -15,  hard_max_deg: 105,
          velocity_max_deg_s: 250, current_max_A: 22, tracking_error_max_deg: 8}
  knee:  {soft_min_deg: -120, soft_max_deg: 2,   hard_min_deg: -125, hard_max_deg: 7,
          velocity_max_deg_s: 250, current_max_A: 15, tracking_error_max_deg: 8}
  ankle: {soft_min_deg: 60,   soft_max_deg: 120, hard_min_deg: 55,   hard_max_deg: 125,
          velocity_max_deg_s: 250, current_max_A: 10, tracking_error_max_deg: 8}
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
