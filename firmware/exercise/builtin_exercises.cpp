#include "firmware/exercise/builtin_exercises.h"

#include <array>

namespace llrr::firmware {
namespace {

// Copies of firmware/exercise/builtin/*.yaml; edit the file and this text together
// (tests/firmware/exercise_builtin_test.cpp compares them).
constexpr std::array<BuiltinExercise, 4> kBuiltins{{
    {"cpm-knee", "firmware/exercise/builtin/cpm-knee.yaml", R"yaml(# Continuous passive motion of the knee: 0 -> 60 deg flexion -> 0 at 30 deg/s (mean sweep speed).
name: cpm-knee
description: knee flexion 0 to 60 deg and back at 30 deg/s; hip and ankle hold their pose
type: cpm
joint: knee
from_deg: 0
to_deg: 60
speed_deg_s: 30
repetitions: 1
hold_s: 0.5
)yaml"},
    {"cpm-hip", "firmware/exercise/builtin/cpm-hip.yaml", R"yaml(# Continuous passive motion of the hip with the knee slightly flexed and the ankle neutral.
name: cpm-hip
description: hip flexion 0 to 30 deg and back at 10 deg/s, knee at 10 deg, three repetitions
type: cpm
joint: hip
from_deg: 0
to_deg: 30
speed_deg_s: 10
repetitions: 3
hold_s: 1.0
hold_pose_deg: {knee: 10, ankle: 0}
)yaml"},
    {"cpm-ankle", "firmware/exercise/builtin/cpm-ankle.yaml", R"yaml(# Continuous passive motion of the ankle: plantarflexion 20 deg to dorsiflexion 15 deg.
name: cpm-ankle
description: ankle -20 deg (plantarflexion) to +15 deg (dorsiflexion) at 10 deg/s, five repetitions
type: cpm
joint: ankle
from_deg: -20
to_deg: 15
speed_deg_s: 10
repetitions: 5
hold_s: 1.0
)yaml"},
    {"gait", "firmware/exercise/builtin/gait.yaml", R"yaml(# A gait-like cycle at 0.5 Hz: heel strike at 0 %, toe-off near 60 %, swing to 100 %.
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
)yaml"},
}};

}  // namespace

std::span<const BuiltinExercise> builtin_exercises() noexcept { return kBuiltins; }

const BuiltinExercise* find_builtin_exercise(std::string_view name) noexcept {
  for (const BuiltinExercise& b : kBuiltins) {
    if (name == b.name) return &b;
  }
  return nullptr;
}

}  // namespace llrr::firmware
