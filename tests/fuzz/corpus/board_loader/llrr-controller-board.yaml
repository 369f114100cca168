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
  absolute: false               # the drives count from 0 at power-up (PROTOCOL.md)

# Joint-side absolute sensors on the gearbox outputs (14-bit magnetic encoders; the CAN frame
# JOINT_SENSOR_<JOINT> carries 14 bits). The motor encoders are referenced to them before
# anything is enabled, then cross-checked on every sample (firmware/README.md, "Joint sensors").
# zero_offset_counts put mid-scale (8192) at the middle of each hard range (hip -50, knee -59,
# ankle 90 deg): raw = zero + round(q * 16384 / 360 deg) never wraps inside the hard range (it
# stays within 8192 +- 3000 counts), so a reading means one angle.
joint_sensors:
  bits: [14, 14, 14]
  zero_offset_counts: [10468, 10877, 4096]
  direction: [1, 1, 1]
  backlash_deg: 0.3             # of the 19:1 gearbox, at the joint (assumed; measure on the robot)
  # backlash 0.3 + 2 x (0.022 sensor count + 0.0046 motor count at the joint) = 0.353 deg is
  # the floor; 1 deg leaves room for the sensor's noise and the gearbox's wind-up under load.
  tolerance_deg: 1.0
  lost_timeout_ms: 20           # 4 sample periods of 5 ms (can.yaml joint_sensor.period_cycles)
  reference_timeout_ms: 100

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
  thermal_resistance_K_W: 4.0   # winding to ambient (motor datasheet)
  time_constant_s: 600          # winding to ambient (motor datasheet)
  ambient_C: 40                 # the worst-case room: the estimate starts there every session
  winding_limit_C: 155          # insulation class F
  margin_K: 10

controller:
  type: computed-torque

telemetry:
  ring_capacity: 8192
