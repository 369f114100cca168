#include "firmware/trajectory/soft_stop.h"

#include <algorithm>
#include <cmath>

namespace llrr::firmware {

SoftStop SoftStop::from_state(const Sample3& at, const SoftStopSettings& settings) noexcept {
  SoftStop s;
  const double v_max = at.vel.cwiseAbs().maxCoeff();
  const double T = std::max(settings.min_duration_s, 1.5 * v_max / settings.deceleration_rad_s2);
  s.duration_s_ = T;
  for (std::size_t j = 0; j < 3; ++j) {
    const Sample1 start = joint_of(at, j);
    const double end_pos = start.pos + 0.5 * start.vel * T + start.acc * T * T / 12.0;
    s.joint_[j] = Quintic::from_boundary(start, {end_pos, 0.0, 0.0}, T);
  }
  return s;
}

double SoftStop::max_duration_s(double max_speed_rad_s, const SoftStopSettings& settings) noexcept {
  return std::max(settings.min_duration_s, 1.5 * max_speed_rad_s / settings.deceleration_rad_s2);
}

Sample3 SoftStop::eval(double tau_s) const noexcept {
  Sample3 out;
  for (std::size_t j = 0; j < 3; ++j) set_joint(out, j, joint_[j].eval(tau_s));
  return out;
}

}  // namespace llrr::firmware
