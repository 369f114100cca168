# Board: the in-process simulator, seated. The controller runs against the world
# worlds/seated-robot.yaml through the plant backend, in virtual time (lockstep,
# deterministic, faster than real time): the robot alone, incremental drive counters, joint
# sensors, end stops, winding heat.
# Seated on a perching seat that slopes 50 deg forward (hip flexion 40): the thigh rests on
# it, the shank hangs. The hip carries the robot's straight leg there (18.2 N m of its 27.4 N m
# cap; cpm-knee's hip winding estimate peaks at 126 C of the 145 C trip); on a level seat (hip
# flexion 90) it would need 28.3 N m, and with a patient's leg ~56 N m, so the board is a
# commissioning board (the robot alone) and its exercises move the knee and the ankle. The session ends with the thigh set down on the seat (session_end below).
# Schema: firmware/README.md. Angles are MODEL angles (sim/ convention), degrees in this file.
board: sim-seated
robot: robot.yaml          # relative to this file; the robot description (sim/README.md)
posture: seated            # supine | seated | standing (firmware/exercise/posture.h)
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
    # robot alone, seated, starting with the thigh on the seat.
    world: worlds/seated-robot.yaml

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

# No patient is attached (the robot alone: the paper's hip drive cannot lift a patient's thigh
# off the seat), so the controller's model is the robot alone (no patient profile).
commissioning: true

current_sensor:
  resolution_A: 0.01

estimator:
  velocity_bandwidth_Hz: 50
  velocity_damping: 1.0

# Seated model angles: hip q1 = hip flexion - 90, knee q2 = -knee flexion, ankle q3 = 90 + dorsiflexion.
# The hip's soft minimum lies below the seat (q1 = -50): the thigh on the seat, pressed in by
# its weight, is inside the limits, and the seat stops it before the hip's hard limit. Its
# maximum, hip flexion 95, contains the seated neutral (hip and knee flexed 90, the loader's
# posture check). Knee and ankle as the standing board (knee 2 past straight..flexion 120;
# ankle plantarflexion 55 (hard)..dorsiflexion 20 (soft)).
limits:
  hip:   {soft_min_deg: -53,  soft_max_deg: 5,   hard_min_deg: -58,  hard_max_deg: 10,
          velocity_max_deg_s: 250, current_max_A: 19.5, tracking_error_max_deg: 8, tracking_corridor_deg: 30,
          torque_max_Nm: 27.4, acceleration_max_deg_s2: 1500}
  knee:  {soft_min_deg: -120, soft_max_deg: 2,   hard_min_deg: -125, hard_max_deg: 7,
          velocity_max_deg_s: 250, current_max_A: 15, tracking_error_max_deg: 8, tracking_corridor_deg: 30,
          torque_max_Nm: 21.6, acceleration_max_deg_s2: 1500}
  ankle: {soft_min_deg: 40,   soft_max_deg: 110, hard_min_deg: 35,   hard_max_deg: 125,
          velocity_max_deg_s: 250, current_max_A: 10, tracking_error_max_deg: 8, tracking_corridor_deg: 30,
          torque_max_Nm: 14.4, acceleration_max_deg_s2: 1500}
  # Counts unchanged this long while the reference moves AND the motor's back-EMF says the
  # joint moved: a dead encoder (stiction alone does not trip it; firmware/safety/README.md).
  frozen_encoder_cycles: 20
  frozen_min_ref_speed_deg_s: 5
  stale_timeout_ms: 3
  enable_timeout_ms: 200
  stop_time_s: 0.35              # the longest controlled stop from 250 deg/s lasts 0.327 s (loader check)

# The winding temperature each motor is estimated at, from its measured current alone: a
# first-order model (firmware/safety/winding_thermal.h) with the motor's resistance from the
# robot description. Trips (fault 33, controlled stop) at winding_limit_C - margin_K.
motor_thermal:
  # The worlds' motor data (as board.yaml). The hip's hold of the robot's leg (8-12 A, 80-170 W)
  # heats it up to ~8 K/s: a CPM of the knee fits, long sessions do not.
  thermal_resistance_K_W: 3.0
  time_constant_s: 60
  ambient_C: 40                 # the worst-case room: the estimate starts there every session
  winding_limit_C: 155          # insulation class F
  margin_K: 10

# How a session ends (firmware/safety/README.md, "Ending a session"): the rest pose sets the
# thigh down on the seat (q1 = -50), the shank hanging vertical (knee flexion 40), the foot
# flat (the robot's foot: 0.4 N m of gravity, below the 0.9 N m the friction holds); the
# lowering then hands the thigh's weight to the seat before the drives go off.
session_end:
  rest_pose_deg: [-50, -40, 90]  # model angles
  speed_deg_s: 10
  lower_time_s: 1.0

controller:
  type: computed-torque

telemetry:
  ring_capacity: 8192
