#include "firmware/trajectory/gait_pattern.h"

#include <algorithm>

#include "firmware/trajectory/quintic.h"

namespace llrr::firmware {

GaitPattern::GaitPattern(const std::array<PeriodicSpline, 3>& curves, double period_s, int cycles,
                         double amplitude_scale) noexcept
    : curves_(curves), period_s_(period_s), cycles_(std::max(0, cycles)), scale_(amplitude_scale) {}

Sample3 GaitPattern::eval(double t_s) const noexcept {
  const double t = std::clamp(t_s, 0.0, duration_s());
  const double P = period_s_;
  // Envelope r(t) in [0, 1] and its time derivatives.
  Sample1 r{1.0, 0.0, 0.0};
  if (t < P) {
    const Sample1 b = min_jerk_blend(t / P);
    r = {b.pos, b.vel / P, b.acc / (P * P)};
  } else if (t > duration_s() - P) {
    const Sample1 b = min_jerk_blend((duration_s() - t) / P);
    r = {b.pos, -b.vel / P, b.acc / (P * P)};
  }
  const double phase = t / P;
  Sample3 out;
  for (std::size_t j = 0; j < 3; ++j) {
    const Sample1 c = curves_[j].eval(phase);
    const double cv = c.vel / P;       // d/dt of the curve
    const double ca = c.acc / (P * P);
    out.pos[j] = scale_ * r.pos * c.pos;
    out.vel[j] = scale_ * (r.vel * c.pos + r.pos * cv);
    out.acc[j] = scale_ * (r.acc * c.pos + 2.0 * r.vel * cv + r.pos * ca);
  }
  return out;
}

}  // namespace llrr::firmware
