#pragma once
// The gait-like cycle (see GaitExercise): fade-in, full cycles, fade-out, hold at neutral.
#include "firmware/exercise/exercise_player.h"
#include "firmware/trajectory/gait_pattern.h"

namespace llrr::firmware {

class GaitPlayer final : public ExercisePlayer {
 public:
  GaitPlayer(const Exercise& exercise, const Posture& posture, const ExerciseLimits& limits, const Vec3& q_start_rad);

 private:
  Sample3 motion(double t_s) const noexcept override { return pattern_.eval(t_s); }
  double motion_duration_s() const noexcept override { return pattern_.duration_s(); }
  // The full-amplitude cycles, between the fade-in and the fade-out period.
  PlanRepetition motion_repetition() const noexcept override {
    return {pattern_.period_s(), pattern_.period_s(), pattern_.cycles()};
  }

  GaitPattern pattern_{};  // anatomical angles
};

}  // namespace llrr::firmware
