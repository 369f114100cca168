# A gait-like cycle at 0.5 Hz: heel strike at 0 %, toe-off near 60 %, swing to 100 %.
# Keyframes are anatomical degrees over the cycle; the curve through them is a periodic
# C2 cubic spline. A fade-in period and a fade-out period surround the full cycles.
name: gait
description: gait-like hip, knee and ankle cycle, 2 s period, 10 cycles
type: gait
period_s: 2.0
cycles: 10
amplitude_scale: 1.0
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
