#include "firmware/exercise/gait_player.h"

#include <stdexcept>

#include "firmware/exercise/joint_names.h"

namespace llrr::firmware {

GaitPlayer::GaitPlayer(const Exercise& exercise, const Posture& posture, const ExerciseLimits& limits,
                       const Vec3& q_start_rad)
    : ExercisePlayer(exercise, posture, limits) {
  const GaitExercise& g = exercise.gait;
  std::array<PeriodicSpline, 3> curves;
  for (std::size_t j = 0; j < 3; ++j) {
    try {
      curves[j] = PeriodicSpline(g.curves[j].phase, g.curves[j].angle_rad);
    } catch (const std::invalid_argument& e) {  // only for exercises not read by load_exercise()
      throw ExerciseRefused("exercise '" + exercise.name + "' (" + exercise.source + "): curves." + kJointNames[j] +
                            ": " + e.what());
    }
  }
  pattern_ = GaitPattern(curves, g.period_s, g.cycles, g.amplitude_scale);
  plan_soft_start(q_start_rad, limits);
}

}  // namespace llrr::firmware
