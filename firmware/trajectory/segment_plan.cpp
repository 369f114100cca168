#include "firmware/trajectory/segment_plan.h"

#include <algorithm>
#include <cmath>

namespace llrr::firmware {

SegmentPlan::SegmentPlan(const Vec3& start_pos) noexcept : start_pos_(start_pos), end_pos_(start_pos) {}

void SegmentPlan::restart(const Vec3& start_pos) noexcept {
  count_ = 0;
  repetitions_ = 1;
  start_pos_ = start_pos;
  end_pos_ = start_pos;
}

bool SegmentPlan::push(const Segment& s, double duration_s) noexcept {
  if (count_ >= kCapacity || !(duration_s > 0.0)) return false;
  segments_[count_] = s;
  start_s_[count_ + 1] = start_s_[count_] + duration_s;
  ++count_;
  return true;
}

bool SegmentPlan::append_move(const Vec3& to, double duration_s) noexcept {
  Segment s;
  for (std::size_t j = 0; j < 3; ++j) s.joint[j] = Quintic::min_jerk(end_pos_[j], to[j], duration_s);
  if (!push(s, duration_s)) return false;
  end_pos_ = to;
  return true;
}

bool SegmentPlan::append_hold(double duration_s) noexcept {
  Segment s;
  for (std::size_t j = 0; j < 3; ++j) s.joint[j] = Quintic::hold(end_pos_[j], duration_s);
  return push(s, duration_s);
}

void SegmentPlan::set_repetitions(int repetitions) noexcept { repetitions_ = std::max(1, repetitions); }

bool SegmentPlan::closes_cycle(double tol) const noexcept {
  return (end_pos_ - start_pos_).cwiseAbs().maxCoeff() <= tol;
}

Sample3 SegmentPlan::sample_cycle(double t_s) const noexcept {
  // Last segment whose start is <= t (binary search over the cumulative start times).
  const auto* first = start_s_.data() + 1;
  const auto* last = start_s_.data() + count_;
  const std::size_t i = static_cast<std::size_t>(std::upper_bound(first, last, t_s) - first);
  Sample3 out;
  const double tau = t_s - start_s_[i];
  for (std::size_t j = 0; j < 3; ++j) set_joint(out, j, segments_[i].joint[j].eval(tau));
  return out;
}

Sample3 SegmentPlan::sample(double t_s) const noexcept {
  Sample3 out;
  if (count_ == 0 || !(t_s > 0.0)) {
    if (count_ == 0) {
      out.pos = start_pos_;
      return out;
    }
    return sample_cycle(0.0);
  }
  const double cycle = cycle_duration_s();
  if (t_s >= duration_s()) return sample_cycle(cycle);
  const double k = std::floor(t_s / cycle);
  return sample_cycle(t_s - k * cycle);
}

}  // namespace llrr::firmware
