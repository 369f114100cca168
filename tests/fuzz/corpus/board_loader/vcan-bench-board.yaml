# Board: the CAN bench in a VM. The firmware runs against drive emulators on the virtual CAN
# interface vcan0 (CAN details: can.yaml, llrr.dbc), and the emulated drives move the same
# world as the simulation (boards/sim/board.yaml): the robot with the reference patient's leg
# strapped on, drive counters that start at 0 wherever the leg is, joint-side sensors sent as
# JOINT_SENSOR frames, end stops, winding heat. The controller's model is this board's
# robot.yaml plus the patient profile's leg (boards/patients/reference.yaml by default).
# With that leg the paper's drives carry cpm-knee and cpm-ankle, and the gait cycle at 70 %
# of its amplitude; cpm-hip (28.5 V at the hip) and the full-amplitude gait (29.1 V) need more
# than the 22.8 V available, and the feasibility check refuses them before anything moves.
# The session runs in virtual time by default: each cycle
# waits (up to feedback_wait_ms of wall time) for the drives' answers, and the emulated plant
# advances one period per command answered, so the bench is deterministic however slowly the
# VM runs (a vcan round trip takes ~ms under qemu TCG, more than a 1 kHz period).
# --realtime paces the loop on the monotonic clock instead (then feedback_wait_ms must fit
# in the period; see hal/socketcan/README.md for what the VM achieves). VM timing is noisy,
# so the overrun policy is looser than on the real controller.
# Schema: firmware/README.md. Angles are MODEL angles (sim/ convention), degrees in this file.
board: vcan-bench
robot: robot.yaml          # relative to this file; the robot description (sim/README.md)
posture: standing           # supine | seated | standing (firmware/exercise/posture.h)
supply_V: 24

loop:
  rate_hz: 1000
  max_consecutive_overruns: 50  # VM scheduling: tolerate bursts, still catch a stalled loop
  max_overruns_in_window: 500   # VM scheduling: half the slots of a second may go, not more
  overrun_window_cycles: 1000
  realtime: false               # virtual time (see above); --realtime for monotonic pacing
  fifo_priority: 80
  cpu: -1

backend:
  type: socketcan
  socketcan:                    # read by the SocketCAN backend's own loader
    iface: vcan0
    can: can.yaml
    # Virtual time: how long (wall clock) a cycle may wait for the answers before a joint
    # counts as not fresh. Far above the VM's round trip (p99 ~2 ms) and its scheduling
    # hiccups (with candump writing over 9p, 20 ms was exceeded 3 cycles in a row in 1 of 4
    # captures), so only a missing answer runs into it. Detection is counted in cycles.
    feedback_wait_ms: 50
  # The emulated drives' plant (llrr-drive-emu reads this section, the firmware does not):
  # the same as boards/sim/board.yaml, so the bench and the simulation drive the same limb.
  plant:
    dt_s: 0.0001                # RK4 step of the plant
    enable_delay_s: 0.002       # drive: enable request -> bridge on (the limb sags meanwhile)
    drive_trip_current_A: 24    # drive's own overcurrent trip (above the firmware limits)
    current_noise_A: 0.0        # std dev of the simulated sensor noise
    noise_seed: 1
    # The world the emulated drives move (relative to this file: boards/sim/worlds/nominal.yaml;
    # llrr-drive-emu --world overrides it). Its start pose is the standing neutral;
    # llrr-drive-emu --start-q-deg H,K,A starts elsewhere.
    world: ../sim/worlds/nominal.yaml

encoders:
  counts_per_motor_rev: 4096    # quadrature counts (4 x 1024 lines) on the motor shaft
  zero_offset_counts: [0, 0, 0]
  direction: [1, 1, 1]
  # Incremental, as on the robot: the drives count from wherever the joint is at power-up, so
  # the zero offsets are found by referencing the joints to the joint sensors first (their
  # JOINT_SENSOR frames, can.yaml joint_sensor).
  absolute: false

# Joint-side sensors: the worlds (boards/sim/worlds/*.yaml) mount 14-bit sensors reading 0 at
# model angle 0 and counting with q; each drive sends its own every joint_sensor.period_cycles
# commands (can.yaml), 14 bits on the wire.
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
  # The motor data the worlds' windings use (../sim/worlds/nominal.yaml, thermal): one node,
  # winding to ambient. The estimate starts in the worst-case room, 15 K above the world's, so
  # it trips early rather than late.
  thermal_resistance_K_W: 3.0
  time_constant_s: 60
  ambient_C: 40                 # the worst-case room: the estimate starts there every session
  winding_limit_C: 155          # insulation class F
  margin_K: 10

controller:
  type: computed-torque

telemetry:
  ring_capacity: 8192
