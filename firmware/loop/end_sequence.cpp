#include "firmware/loop/end_sequence.h"

#include <cmath>

namespace llrr::firmware {

double end_sequence_bound_s(const EndSequenceSettings& s, const Vec3& lo_rad, const Vec3& hi_rad) noexcept {
  if (!s.enabled) return 0.0;
  double move_s = 0.0;
  for (Eigen::Index j = 0; j < 3; ++j) {
    move_s = std::fmax(move_s, min_jerk_duration_for_mean_speed(hi_rad[j] - lo_rad[j], s.speed_rad_s));
  }
  return s.lead_in_s + move_s + s.settle_s + s.lower_time_s + s.standstill_timeout_s + s.standstill_s;
}

void EndSequence::begin(double t_s, const Vec3& from_q_rad) noexcept {
  move_s_ = 0.0;
  for (Eigen::Index j = 0; j < 3; ++j) {
    move_s_ = std::fmax(move_s_,
                        min_jerk_duration_for_mean_speed(s_.rest_pose_rad[j] - from_q_rad[j], s_.speed_rad_s));
  }
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    move_[j] = move_s_ > 0.0 ? Quintic::min_jerk(from_q_rad[e], s_.rest_pose_rad[e], move_s_)
                             : Quintic::hold(s_.rest_pose_rad[e], 0.0);
  }
  t0_s_ = t_s + s_.lead_in_s;
  lower_t0_s_ = -1.0;
  still_since_s_ = -1.0;
  stage_ = Stage::kResting;
}

Reference EndSequence::reference(double t_s) const noexcept {
  Reference r;
  const double tau = std::fmin(std::fmax(t_s - t0_s_, 0.0), move_s_);
  const bool moving = stage_ == Stage::kResting && t_s - t0_s_ < move_s_;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    const Sample1 p = move_[j].eval(tau);  // tau clamped at 0: the lead-in's hold
    r.q_rad[e] = moving ? p.pos : s_.rest_pose_rad[e];
    r.qd_rad_s[e] = moving ? p.vel : 0.0;
    r.qdd_rad_s2[e] = moving ? p.acc : 0.0;
  }
  return r;
}

double EndSequence::output_scale(double t_s) const noexcept {
  if (stage_ == Stage::kResting || stage_ == Stage::kIdle) return 1.0;
  if (stage_ == Stage::kReleased) return 0.0;
  return s_.lower_time_s > 0.0 ? std::fmax(0.0, 1.0 - (t_s - lower_t0_s_) / s_.lower_time_s) : 0.0;
}

bool EndSequence::update(double t_s, const Vec3& qd_rad_s) noexcept {
  switch (stage_) {
    case Stage::kIdle: return false;
    case Stage::kReleased: return true;
    case Stage::kResting:
      if (t_s - t0_s_ >= move_s_ + s_.settle_s) {
        lower_t0_s_ = t_s;
        still_since_s_ = -1.0;
        stage_ = Stage::kLowering;
      }
      return false;
    case Stage::kLowering: break;
  }
  if (output_scale(t_s) > 0.0) return false;
  bool still = true;
  for (Eigen::Index j = 0; j < 3; ++j) still = still && std::fabs(qd_rad_s[j]) < s_.standstill_speed_rad_s;
  if (!still) {
    still_since_s_ = -1.0;
  } else if (still_since_s_ < 0.0) {
    still_since_s_ = t_s;
  }
  const double ramp_end_s = lower_t0_s_ + s_.lower_time_s;
  const bool at_rest = still_since_s_ >= 0.0 && t_s - still_since_s_ >= s_.standstill_s;
  if (at_rest || t_s - ramp_end_s >= s_.standstill_timeout_s) stage_ = Stage::kReleased;
  return stage_ == Stage::kReleased;
}

}  // namespace llrr::firmware
