#include "firmware/exercise/exercise_player.h"

#include <algorithm>
#include <cmath>

#include "firmware/exercise/cpm_player.h"
#include "firmware/exercise/gait_player.h"
#include "firmware/exercise/validation.h"

namespace llrr::firmware {

ExercisePlayer::ExercisePlayer(const Exercise& exercise, const Posture& posture, const ExerciseLimits& limits)
    : name_(exercise.name),
      source_(exercise.source),
      type_(exercise.type),
      posture_(posture),
      stop_settings_(limits.stop) {}

void ExercisePlayer::restart_from(const Vec3& q_rad) noexcept {
  if (!q_rad.allFinite()) return;
  const Vec3 first = posture_.to_model_rad(motion(0.0).pos);
  start_.restart(q_rad);
  if (start_s_ == 0.0 && (first - q_rad).cwiseAbs().maxCoeff() > 0.0) start_s_ = start_min_duration_s_;
  if (start_s_ > 0.0) start_.append_move(first, start_s_);
}

void ExercisePlayer::plan_soft_start(const Vec3& q_start_rad, const ExerciseLimits& limits) {
  start_min_duration_s_ = limits.start_min_duration_s;
  const Vec3 first = posture_.to_model_rad(motion(0.0).pos);
  const double farthest = (first - q_start_rad).cwiseAbs().maxCoeff();
  start_ = SegmentPlan(q_start_rad);
  start_s_ = 0.0;
  if (q_start_rad.allFinite() && farthest == 0.0) return;  // already there
  // A non-finite measured pose gets a (non-finite) soft start too, so validation refuses it.
  start_s_ = std::max(limits.start_min_duration_s,
                      min_jerk_duration_for_mean_speed(farthest, limits.start_speed_rad_s));
  if (!(start_s_ > 0.0) || !std::isfinite(start_s_)) start_s_ = 1.0;
  start_.append_move(first, start_s_);
}

Sample3 ExercisePlayer::nominal(double t_s) const noexcept {
  if (t_s < start_s_) return start_.sample(t_s);
  return posture_.to_model(motion(t_s - start_s_));
}

Reference ExercisePlayer::sample(double t_s) noexcept {
  if (stopping_ && t_s >= stop_t0_s_) return to_reference(stop_.eval(t_s - stop_t0_s_));
  return to_reference(nominal(t_s));
}

void ExercisePlayer::request_stop(double t_s) noexcept {
  if (stopping_) return;  // the first request wins: a second one must not restart the braking
  const double t = std::max(0.0, t_s);
  stopping_ = true;
  stop_t0_s_ = t;
  stop_ = SoftStop::from_state(nominal(t), stop_settings_);
}

void ExercisePlayer::request_stop_from(double t_s, const Vec3& q_rad, const Vec3& qd_rad_s) noexcept {
  if (stopping_) return;
  stopping_ = true;
  stop_t0_s_ = std::max(0.0, t_s);
  Sample3 measured;
  measured.pos = q_rad;
  measured.vel = qd_rad_s;
  stop_ = SoftStop::from_state(measured, stop_settings_);
}

PlanRepetition ExercisePlayer::repetition() const noexcept {
  PlanRepetition r = motion_repetition();
  r.start_s += start_s_;
  return r;
}

bool ExercisePlayer::finished(double t_s) const noexcept {
  if (stopping_) return t_s >= stop_end_s();
  return t_s >= duration_s();
}

std::unique_ptr<ExercisePlayer> make_exercise_player(const Exercise& exercise, const Posture& posture,
                                                     const ExerciseLimits& limits, const Vec3& q_start_rad) {
  switch (exercise.type) {
    case ExerciseType::kCpm: return std::make_unique<CpmPlayer>(exercise, posture, limits, q_start_rad);
    case ExerciseType::kGait: return std::make_unique<GaitPlayer>(exercise, posture, limits, q_start_rad);
  }
  throw ExerciseRefused("exercise '" + exercise.name + "': unknown type");
}

std::unique_ptr<ExercisePlayer> compile_exercise(const Exercise& exercise, const Posture& posture,
                                                 const ExerciseLimits& limits, const Vec3& q_start_rad,
                                                 double until_s) {
  std::unique_ptr<ExercisePlayer> player = make_exercise_player(exercise, posture, limits, q_start_rad);
  ValidationOptions v;
  if (until_s > 0.0) v.until_s = until_s;
  if (const std::optional<std::string> error = validate(*player, limits, v)) throw ExerciseRefused(*error);
  return player;
}

}  // namespace llrr::firmware
