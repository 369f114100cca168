#pragma once
// A piecewise plan for three joints: minimum-jerk moves and holds, stored in a fixed-capacity
// array and optionally repeated as a cycle. Built before a session; sampled in real time.
#include <array>
#include <cstddef>

#include "firmware/trajectory/quintic.h"

namespace llrr::firmware {

class SegmentPlan {
 public:
  static constexpr std::size_t kCapacity = 64;

  explicit SegmentPlan(const Vec3& start_pos) noexcept;

  // Build time. Each returns false (and changes nothing) when the plan is full or duration <= 0.
  bool append_move(const Vec3& to, double duration_s) noexcept;  // every joint min-jerk to `to`
  bool append_hold(double duration_s) noexcept;
  // Empties the plan, which then starts (and, until a segment is appended, stays) at start_pos.
  void restart(const Vec3& start_pos) noexcept;
  // The segments form one cycle played `repetitions` times; the cycle must end where it began
  // (closes_cycle()) for the repetition to be continuous.
  void set_repetitions(int repetitions) noexcept;

  // Real-time. t is clamped to [0, duration_s()]: before, the start pose; after, the end pose.
  Sample3 sample(double t_s) const noexcept;

  double cycle_duration_s() const noexcept { return start_s_[count_]; }
  double duration_s() const noexcept { return cycle_duration_s() * repetitions_; }
  int repetitions() const noexcept { return repetitions_; }
  std::size_t size() const noexcept { return count_; }
  const Vec3& start_pos() const noexcept { return start_pos_; }
  const Vec3& end_pos() const noexcept { return end_pos_; }
  bool closes_cycle(double tol = 1e-12) const noexcept;

 private:
  struct Segment {
    std::array<Quintic, 3> joint{};
  };
  bool push(const Segment& s, double duration_s) noexcept;
  Sample3 sample_cycle(double t_s) const noexcept;

  std::array<Segment, kCapacity> segments_{};
  std::array<double, kCapacity + 1> start_s_{};  // start_s_[i]: start of segment i in the cycle
  std::size_t count_ = 0;
  int repetitions_ = 1;
  Vec3 start_pos_;
  Vec3 end_pos_;
};

}  // namespace llrr::firmware
