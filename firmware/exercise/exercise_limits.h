#pragma once
// What an exercise must fit before it may start: per-joint soft limits in MODEL angles (from
// the board's soft limits), velocity and acceleration limits, and how gently the soft start
// and soft stop move. Plain data with defaults; the board file fills it.
#include <array>
#include <limits>

#include "firmware/exercise/posture.h"
#include "firmware/trajectory/soft_stop.h"

namespace llrr::firmware {

struct JointExerciseLimits {
  double min_rad = 0.0;  // model angle
  double max_rad = 0.0;
  double max_velocity_rad_s = 0.0;
  double max_acceleration_rad_s2 = std::numeric_limits<double>::infinity();  // inf = not checked
};

struct ExerciseLimits {
  std::array<JointExerciseLimits, 3> joint{};
  // Soft start: the joint that has farthest to go moves at this MEAN speed (others take the same
  // time), never quicker than start_min_duration_s.
  double start_speed_rad_s = 0.17453292519943295;  // 10 deg/s
  double start_min_duration_s = 1.0;
  SoftStopSettings stop{};
  // Validation samples the plan every sample_period_s (and the soft stop from every
  // stop_check_period_s along it).
  double sample_period_s = 0.001;
  double stop_check_period_s = 0.005;
};

// Limits that the built-in exercises fit, for a board that gives none (and for tests):
// supine: hip q1 in [-10, 100] deg, knee q2 in [-120, 2] deg, ankle q3 in [60, 120] deg;
// seated: hip q1 in [-40, 30] deg; standing: hip q1 in [-100, 0] deg (knee, ankle as supine);
// velocity 200 deg/s per joint, acceleration 1500 deg/s^2 per joint.
ExerciseLimits default_exercise_limits(const Posture& posture) noexcept;

}  // namespace llrr::firmware
