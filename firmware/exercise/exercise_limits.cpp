#include "firmware/exercise/exercise_limits.h"

#include <numbers>

namespace llrr::firmware {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
}  // namespace

ExerciseLimits default_exercise_limits(const Posture& posture) noexcept {
  ExerciseLimits l;
  const double v = 200.0 * kDeg;
  const double a = 1500.0 * kDeg;
  l.joint[1] = {-120.0 * kDeg, 2.0 * kDeg, v, a};
  l.joint[2] = {60.0 * kDeg, 120.0 * kDeg, v, a};
  switch (posture.kind()) {
    case Posture::Kind::kSupine:
      l.joint[0] = {-10.0 * kDeg, 100.0 * kDeg, v, a};
      break;
    case Posture::Kind::kSeated:
      l.joint[0] = {-40.0 * kDeg, 30.0 * kDeg, v, a};
      break;
    case Posture::Kind::kStanding:
      l.joint[0] = {-100.0 * kDeg, 0.0 * kDeg, v, a};
      break;
  }
  return l;
}

}  // namespace llrr::firmware
