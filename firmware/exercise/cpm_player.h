#pragma once
// Continuous passive motion of one joint (see CpmExercise), the other joints held.
#include "firmware/exercise/exercise_player.h"

namespace llrr::firmware {

class CpmPlayer final : public ExercisePlayer {
 public:
  // Throws ExerciseRefused if the plan does not fit in SegmentPlan (it always does today).
  CpmPlayer(const Exercise& exercise, const Posture& posture, const ExerciseLimits& limits, const Vec3& q_start_rad);

  double sweep_duration_s() const noexcept { return sweep_s_; }

 private:
  Sample3 motion(double t_s) const noexcept override { return plan_.sample(t_s); }
  double motion_duration_s() const noexcept override { return plan_.duration_s(); }
  PlanRepetition motion_repetition() const noexcept override {
    return {0.0, plan_.cycle_duration_s(), plan_.repetitions()};
  }

  SegmentPlan plan_{Vec3::Zero()};  // anatomical angles
  double sweep_s_ = 0.0;
};

}  // namespace llrr::firmware
