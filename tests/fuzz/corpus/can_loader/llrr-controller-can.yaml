# Drive bus of this board: CAN 2.0A, 11-bit ids. Wire format, timing and the meaning of every
# key: hal/can_protocol/PROTOCOL.md. Ids default to the CiA 301 predefined connection set
# (feedback 0x180+node, EMCY 0x080+node, heartbeat 0x700+node); any of them may be overridden
# per drive (feedback_id, emcy_id, heartbeat_id). Frames and signals: llrr.dbc beside this file.
bitrate_bps: 1000000
command_id: 0x200            # one broadcast command for the three drives, every cycle
sync:
  enabled: false             # the command frame is the sync point; no separate SYNC
  id: 0x080
heartbeat_period_ms: 100     # each drive's heartbeat producer time
emcy_inhibit_ms: 10          # a drive sends at most one EMCY per 10 ms
feedback_timeout_cycles: 3   # controller: 3 cycles without fresh feedback -> fault
command_timeout_ms: 5        # drive: 5 ms without a valid command -> bridge off + fault
drives:
  hip:   {node_id: 1}
  knee:  {node_id: 2}
  ankle: {node_id: 3}
