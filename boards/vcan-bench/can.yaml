# Drive bus of this board: CAN 2.0A, 11-bit ids. Wire format, timing and the meaning of every
# key: hal/can_protocol/PROTOCOL.md. Ids default to the CiA 301 predefined connection set
# (feedback 0x180+node, EMCY 0x080+node, heartbeat 0x700+node, joint sensor 0x280+node); any
# of them may be overridden per drive (feedback_id, emcy_id, heartbeat_id, joint_sensor_id,
# sdo_request_id 0x600+node, sdo_response_id 0x580+node).
# Frames and signals: llrr.dbc beside this file.
bitrate_bps: 1000000
command_id: 0x200            # one broadcast command for the three drives, every cycle
sync:
  enabled: false             # the command frame is the sync point; no separate SYNC
  id: 0x080
heartbeat_period_ms: 100     # each drive's heartbeat producer time
# The emulated drives' heartbeats come from a thread or process of the same (emulated, shared)
# machine, which stalls for a few 100 ms under load (measured gaps up to ~300 ms), so the
# consumer is loose here as the watchdog is below; the robot's can.yaml keeps 250 ms.
heartbeat_consumer_ms: 1000  # controller: a drive whose last heartbeat is older than this is lost (0: off)
emcy_inhibit_ms: 100         # a drive sends at most one EMCY per 100 ms (the faults are in every feedback)
feedback_timeout_cycles: 3   # controller: 3 cycles without fresh feedback -> fault
# The bench board runs the controller in virtual time (no wall-clock rhythm, and a shared or
# emulated host stalls for ms at a time), so the drives' watchdog is loose here; the robot's
# can.yaml keeps 5 ms. Frame-level timeout behaviour is tested with 5 ms (socketcan_logic_test).
command_timeout_ms: 500      # drive: 500 ms without a valid command -> bridge off + fault
joint_sensor:
  period_cycles: 5           # joint j answers command s with its joint-sensor frame when s % 5 == j
drives:
  hip:   {node_id: 1}
  knee:  {node_id: 2}
  ankle: {node_id: 3}
