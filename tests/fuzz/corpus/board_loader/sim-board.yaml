# Board: the in-process simulator. The controller runs against the world
# worlds/nominal.yaml through the plant backend, in virtual time (lockstep, deterministic,
# faster than real time): the robot with the reference patient's leg strapped on, drive
# counters that start at 0 wherever the leg is, joint-side sensors, end stops, winding heat.
# The controller's model is this board's robot.yaml plus the patient profile's leg
# (boards/patients/reference.yaml by default), never the world's parameters.
# Patient upright (treadmill-style gait training): the leg hangs from the hip, and a limb
# released by a fault sinks towards hanging, away from the hard limits. With the reference
# patient's leg the paper's drives carry cpm-knee, cpm-ankle and the gait cycle at 70 % of its
# amplitude (exercises/gait-70.yaml); cpm-hip (28.5 V at the hip, flexed 30 deg) and the
# full-amplitude gait (29.1 V; 22.8 V available) are refused before anything moves.
# supine.yaml is the lying variant (CPM only, robot alone: there the hip needs ~18 A of its
# 20 A stall current just to hold the robot's straight leg horizontal, so no patient's leg).
# Schema: firmware/README.md. Angles are MODEL angles (sim/ convention), degrees in this file.
board: sim
robot: robot.yaml          # relative to this file; the robot description (sim/README.md)
posture: standing           # supine | seated | standing (firmware/exercise/posture.h)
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
    # The world simulated (relative to this file; llrr-firmware --world overrides it). Its start
    # pose is the standing neutral; llrr-firmware --start-q-deg H,K,A starts elsewhere.
    world: worlds/nominal.yaml

encoders:
  counts_per_motor_rev: 4096    # quadrature counts (4 x 1024 lines) on the motor shaft
  zero_offset_counts: [0, 0, 0]
  direction: [1, 1, 1]
  # Incremental, as on the robot: the drives count from wherever the joint is at power-up, so
  # the zero offsets are found by referencing the joints to the joint sensors first.
  absolute: false

# Joint-side sensors: the worlds (boards/sim/worlds/*.yaml) mount 14-bit sensors reading 0 at
# model angle 0 and counting with q.
joint_sensors:
  bits: [14, 14, 14]
  zero_offset_counts: [0, 0, 0]   # the worlds' mounting; the raw reading wraps at q = 0 (the
                                  # hip's range crosses it), which the conversion's window,
                                  # one turn centred on the hard range, reads unambiguously
  direction: [1, 1, 1]
  backlash_deg: 0.3
  tolerance_deg: 1.0              # floor 0.353 = 0.3 + 2 x (0.022 + 0.0046); noise and wind-up
  lost_timeout_ms: 20
  reference_timeout_ms: 100

# A patient is attached: the controller's model is the robot plus the patient profile's leg
# (--patient FILE; default boards/patients/reference.yaml), whose range of motion tightens
# the limits below.
commissioning: false

current_sensor:
  resolution_A: 0.01

estimator:
  velocity_bandwidth_Hz: 50
  velocity_damping: 1.0

# Standing model angles: hip q1 = hip flexion - 90, knee q2 = -knee flexion, ankle q3 = 90 + dorsiflexion.
limits:
  hip:   {soft_min_deg: -100, soft_max_deg: 0,   hard_min_deg: -105, hard_max_deg: 5,
          velocity_max_deg_s: 250, current_max_A: 19, tracking_error_max_deg: 5, tracking_corridor_deg: 30,
          torque_max_Nm: 27.4, acceleration_max_deg_s2: 1500}
  knee:  {soft_min_deg: -120, soft_max_deg: 2,   hard_min_deg: -125, hard_max_deg: 7,
          velocity_max_deg_s: 250, current_max_A: 15, tracking_error_max_deg: 5, tracking_corridor_deg: 30,
          torque_max_Nm: 21.6, acceleration_max_deg_s2: 1500}
  ankle: {soft_min_deg: 60,   soft_max_deg: 120, hard_min_deg: 55,   hard_max_deg: 125,
          velocity_max_deg_s: 250, current_max_A: 10, tracking_error_max_deg: 5, tracking_corridor_deg: 30,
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
  # The motor data the worlds' windings use (worlds/nominal.yaml, thermal): one node, winding
  # to ambient. The estimate starts in the worst-case room, 15 K above the world's, so it
  # trips early rather than late.
  thermal_resistance_K_W: 3.0
  time_constant_s: 60
  ambient_C: 40                 # the worst-case room: the estimate starts there every session
  winding_limit_C: 155          # insulation class F
  margin_K: 10

controller:
  type: computed-torque

telemetry:
  ring_capacity: 8192
