# Board: the in-process simulator, lying. The controller runs against the world
# worlds/supine-robot.yaml through the plant backend, in virtual time (lockstep,
# deterministic, faster than real time): the robot alone, incremental drive counters, joint
# sensors, end stops, winding heat.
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
    # The world simulated (relative to this file; llrr-firmware --world overrides it): the
    # robot alone, lying, starting at the supine neutral.
    world: worlds/supine-robot.yaml

encoders:
  counts_per_motor_rev: 4096    # quadrature counts (4 x 1024 lines) on the motor shaft
  zero_offset_counts: [0, 0, 0]
  direction: [1, 1, 1]
  # Incremental, as on the robot: referenced to the joint sensors first.
  absolute: false

# Joint-side sensors as in board.yaml (the worlds' 14-bit sensors, reading 0 at model angle 0).
joint_sensors:
  bits: [14, 14, 14]
  zero_offset_counts: [0, 0, 0]
  direction: [1, 1, 1]
  backlash_deg: 0.3
  tolerance_deg: 1.0
  lost_timeout_ms: 20
  reference_timeout_ms: 100

# No patient is attached (the robot alone: lying, the paper's drives cannot hold a patient's
# leg), so the controller's model is the robot alone (no patient profile; firmware/README.md).
commissioning: true

current_sensor:
  resolution_A: 0.01

estimator:
  velocity_bandwidth_Hz: 50
  velocity_damping: 1.0

# Supine model angles: hip q1 = hip flexion, knee q2 = -knee flexion, ankle q3 = 90 + dorsiflexion.
limits:
  hip:   {soft_min_deg: -10,  soft_max_deg: 100, hard_min_deg: -15,  hard_max_deg: 105,
          velocity_max_deg_s: 250, current_max_A: 19.5, tracking_error_max_deg: 8, tracking_corridor_deg: 30,
          torque_max_Nm: 27.4, acceleration_max_deg_s2: 1500}
  knee:  {soft_min_deg: -120, soft_max_deg: 2,   hard_min_deg: -125, hard_max_deg: 7,
          velocity_max_deg_s: 250, current_max_A: 15, tracking_error_max_deg: 8, tracking_corridor_deg: 30,
          torque_max_Nm: 21.6, acceleration_max_deg_s2: 1500}
  ankle: {soft_min_deg: 60,   soft_max_deg: 120, hard_min_deg: 55,   hard_max_deg: 125,
          velocity_max_deg_s: 250, current_max_A: 10, tracking_error_max_deg: 8, tracking_corridor_deg: 30,
          torque_max_Nm: 14.4, acceleration_max_deg_s2: 1500}
  # Counts unchanged this long while the reference moves AND the motor's back-EMF says the
  # joint moved: a dead encoder (stiction alone does not trip it; firmware/safety/README.md).
  frozen_encoder_cycles: 20
  frozen_min_ref_speed_deg_s: 5
  stale_timeout_ms: 3
  enable_timeout_ms: 200
  stop_time_s: 0.35

# The winding temperature each motor is estimated at, from its measured current alone: a
# first-order model (firmware/safety/winding_thermal.h) with the motor's resistance from the
# robot description. Trips (fault 33, controlled stop) at winding_limit_C - margin_K.
motor_thermal:
  # The worlds' motor data (as board.yaml). The hip's ~18 A hold dissipates ~390 W: the estimate
  # reaches the trip within seconds, so only short sessions fit this board.
  thermal_resistance_K_W: 3.0
  time_constant_s: 60
  ambient_C: 40                 # the worst-case room: the estimate starts there every session
  winding_limit_C: 155          # insulation class F
  margin_K: 10

controller:
  type: computed-torque

telemetry:
  ring_capacity: 8192
