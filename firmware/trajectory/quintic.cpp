#include "firmware/trajectory/quintic.h"

#include <algorithm>
#include <cmath>

namespace llrr::firmware {

double min_jerk_duration_for_mean_speed(double delta, double speed) noexcept { return std::abs(delta) / speed; }

double min_jerk_duration_for_peak_speed(double delta, double peak_speed) noexcept {
  return kMinJerkPeakSpeedFactor * std::abs(delta) / peak_speed;
}

Quintic Quintic::hold(double pos, double duration_s) noexcept {
  Quintic q;
  q.c_[0] = pos;
  q.end_ = {pos, 0.0, 0.0};
  q.duration_s_ = std::max(0.0, duration_s);
  return q;
}

Quintic Quintic::min_jerk(double from, double to, double duration_s) noexcept {
  return from_boundary({from, 0.0, 0.0}, {to, 0.0, 0.0}, duration_s);
}

Quintic Quintic::from_boundary(const Sample1& s, const Sample1& e, double T) noexcept {
  if (!(T > 0.0)) return hold(e.pos, 0.0);
  Quintic q;
  const double h = e.pos - s.pos;
  const double T2 = T * T;
  const double T3 = T2 * T;
  q.c_[0] = s.pos;
  q.c_[1] = s.vel;
  q.c_[2] = 0.5 * s.acc;
  q.c_[3] = (20.0 * h - (8.0 * e.vel + 12.0 * s.vel) * T - (3.0 * s.acc - e.acc) * T2) / (2.0 * T3);
  q.c_[4] = (-30.0 * h + (14.0 * e.vel + 16.0 * s.vel) * T + (3.0 * s.acc - 2.0 * e.acc) * T2) / (2.0 * T3 * T);
  q.c_[5] = (12.0 * h - 6.0 * (e.vel + s.vel) * T + (e.acc - s.acc) * T2) / (2.0 * T3 * T2);
  q.end_ = e;
  q.duration_s_ = T;
  return q;
}

Sample1 Quintic::eval(double tau_s) const noexcept {
  if (tau_s >= duration_s_) return end_;
  const double t = std::max(tau_s, 0.0);
  const auto& c = c_;
  Sample1 out;
  out.pos = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * (c[4] + t * c[5]))));
  out.vel = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * (4.0 * c[4] + t * 5.0 * c[5])));
  out.acc = 2.0 * c[2] + t * (6.0 * c[3] + t * (12.0 * c[4] + t * 20.0 * c[5]));
  return out;
}

Sample1 min_jerk_blend(double u) noexcept {
  if (u <= 0.0) return {0.0, 0.0, 0.0};
  if (u >= 1.0) return {1.0, 0.0, 0.0};
  const double u2 = u * u;
  const double w = 1.0 - u;
  return {u2 * u * (10.0 + u * (-15.0 + 6.0 * u)), 30.0 * u2 * w * w, 60.0 * u * w * (1.0 - 2.0 * u)};
}

}  // namespace llrr::firmware
