#include "firmware/exercise/cpm_player.h"

namespace llrr::firmware {

CpmPlayer::CpmPlayer(const Exercise& exercise, const Posture& posture, const ExerciseLimits& limits,
                     const Vec3& q_start_rad)
    : ExercisePlayer(exercise, posture, limits) {
  const CpmExercise& cpm = exercise.cpm;
  // Joints without a hold pose in the file keep the pose they are measured at.
  Vec3 from = posture.to_anatomical_rad(q_start_rad);
  for (std::size_t j = 0; j < 3; ++j) {
    if (cpm.hold_pose_rad[j]) from[j] = *cpm.hold_pose_rad[j];
  }
  from[cpm.joint] = cpm.from_rad;
  Vec3 to = from;
  to[cpm.joint] = cpm.to_rad;
  sweep_s_ = min_jerk_duration_for_mean_speed(cpm.to_rad - cpm.from_rad, cpm.speed_rad_s);

  plan_ = SegmentPlan(from);
  bool ok = plan_.append_move(to, sweep_s_);
  if (cpm.hold_s > 0.0) ok = ok && plan_.append_hold(cpm.hold_s);
  ok = ok && plan_.append_move(from, sweep_s_);
  if (cpm.hold_s > 0.0) ok = ok && plan_.append_hold(cpm.hold_s);
  if (!ok) throw ExerciseRefused("exercise '" + exercise.name + "' (" + exercise.source + "): plan does not fit");
  plan_.set_repetitions(cpm.repetitions);
  plan_soft_start(q_start_rad, limits);
}

}  // namespace llrr::firmware
