# The built-in gait cycle (firmware/exercise/builtin/gait.yaml) at 70 % of its amplitude: what
# the paper's drives carry with the reference patient's leg upright (boards/sim/board.yaml).
# At full amplitude the hip needs 29.1 V at 1.46 s (22.8 V available) and the session is
# refused before anything moves; 0.8 still needs 24.7 V. A smaller range of motion is how
# robot-assisted gait training usually starts. Same keyframes, same 0.5 Hz.
name: gait-70
description: gait-like hip, knee and ankle cycle at 70 % amplitude, 2 s period, 10 cycles
type: gait
period_s: 2.0
cycles: 10
amplitude_scale: 0.7
curves:
  hip:
    phase_pct: [0, 15, 35, 52, 65, 80, 90]
    angle_deg: [28, 22, 5, -5, 5, 26, 30]
  knee:
    phase_pct: [0, 12, 25, 40, 55, 65, 73, 82, 92]
    angle_deg: [4, 15, 10, 5, 18, 45, 58, 45, 12]
  ankle:
    phase_pct: [0, 8, 30, 48, 60, 66, 78, 90]
    angle_deg: [0, -5, 6, 10, -5, -15, -4, 2]
