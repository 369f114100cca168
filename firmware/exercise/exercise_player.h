#pragma once
// A compiled exercise: soft start from the measured pose, the exercise itself, and a soft stop
// on request. Everything is built and validated in compile_exercise(); sample() and
// request_stop() only evaluate polynomials held in fixed-size members.
#include <memory>
#include <stdexcept>
#include <string>

#include "firmware/exercise/exercise.h"
#include "firmware/exercise/exercise_limits.h"
#include "firmware/exercise/plan_windows.h"
#include "firmware/exercise/posture.h"
#include "firmware/exercise/reference_source.h"
#include "firmware/trajectory/segment_plan.h"
#include "firmware/trajectory/soft_stop.h"

namespace llrr::firmware {

// The exercise does not fit the limits; what() says which limit, where and when.
class ExerciseRefused : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class ExercisePlayer : public ReferenceSource {
 public:
  // ReferenceSource. Times are seconds since the player was started; t < 0 reads as 0.
  Reference sample(double t_s) noexcept final;
  void request_stop(double t_s) noexcept final;
  void request_stop_from(double t_s, const Vec3& q_rad, const Vec3& qd_rad_s) noexcept final;
  bool finished(double t_s) const noexcept final;
  // The soft start again from q_rad, over the same duration (its validation holds for a
  // start a few tenths of a degree from the planned one: the pose the limb sagged to while
  // the drives were enabling).
  void restart_from(const Vec3& q_rad) noexcept final;

  // The reference without any stop (what validation checks), as model-angle samples.
  Sample3 nominal(double t_s) const noexcept;
  // Soft start + exercise; afterwards the last pose holds.
  double duration_s() const noexcept { return start_s_ + motion_duration_s(); }
  double soft_start_duration_s() const noexcept { return start_s_; }
  bool stop_requested() const noexcept { return stopping_; }
  double stop_end_s() const noexcept { return stop_t0_s_ + stop_.duration_s(); }

  const std::string& name() const noexcept { return name_; }
  const std::string& source() const noexcept { return source_; }
  ExerciseType type() const noexcept { return type_; }
  const Posture& posture() const noexcept { return posture_; }
  const SoftStopSettings& stop_settings() const noexcept { return stop_settings_; }
  // Where the plan repeats itself (player time): `count` copies of [start_s, start_s + period_s)
  // back to back, so any point of a later copy is a point of the first one. Validation walks
  // the first and the last copy only (plan_windows.h).
  PlanRepetition repetition() const noexcept;

 protected:
  ExercisePlayer(const Exercise& exercise, const Posture& posture, const ExerciseLimits& limits);
  // Called once by the (final) subclass constructor, when motion() is ready.
  void plan_soft_start(const Vec3& q_start_rad, const ExerciseLimits& limits);

  // The exercise proper, in ANATOMICAL angles, t from its own start.
  virtual Sample3 motion(double t_s) const noexcept = 0;
  virtual double motion_duration_s() const noexcept = 0;
  // The same, in the exercise's own time; by default the plan does not repeat.
  virtual PlanRepetition motion_repetition() const noexcept { return {}; }

 private:
  std::string name_;
  std::string source_;
  ExerciseType type_;
  Posture posture_;
  SoftStopSettings stop_settings_;
  SegmentPlan start_{Vec3::Zero()};  // model angles
  double start_min_duration_s_ = 1.0;
  double start_s_ = 0.0;
  bool stopping_ = false;
  double stop_t0_s_ = 0.0;
  SoftStop stop_{};
};

// Builds the player without checking it: compile_exercise() below, or validate() before use.
// Throws ExerciseRefused only for a plan that cannot be built.
std::unique_ptr<ExercisePlayer> make_exercise_player(const Exercise& exercise, const Posture& posture,
                                                     const ExerciseLimits& limits, const Vec3& q_start_rad);

// Builds the player and checks it (validate()). Throws ExerciseRefused if it does not fit
// `limits` from the measured pose q_start_rad (model angles); nothing is returned then, so
// nothing can move. until_s > 0: the session ends (soft stop) by then, so only the plan up to
// until_s and the stop from there are checked.
std::unique_ptr<ExercisePlayer> compile_exercise(const Exercise& exercise, const Posture& posture,
                                                 const ExerciseLimits& limits, const Vec3& q_start_rad,
                                                 double until_s = 0.0);

}  // namespace llrr::firmware
