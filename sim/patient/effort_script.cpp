#include "sim/patient/effort_script.h"

namespace llrr::sim {
namespace {

double lerp(double x0, double y0, double x1, double y1, double x) noexcept {
  return y0 + (y1 - y0) * (x - x0) / (x1 - x0);
}

double time_curve(const EffortCurve& c, double t) noexcept {
  if (t <= c.x[0]) return c.torque_Nm[0];
  const std::size_t last = c.count - 1;
  if (t >= c.x[last]) return c.torque_Nm[last];
  std::size_t k = 0;
  while (k + 1 < last && c.x[k + 1] <= t) ++k;  // last segment with x[k] <= t
  return lerp(c.x[k], c.torque_Nm[k], c.x[k + 1], c.torque_Nm[k + 1], t);
}

// Periodic in phase p in [0, 1): from the last point it wraps to the first one period later.
double phase_curve(const EffortCurve& c, double p) noexcept {
  const std::size_t last = c.count - 1;
  if (p < c.x[0]) return lerp(c.x[last] - 1.0, c.torque_Nm[last], c.x[0], c.torque_Nm[0], p);
  if (p >= c.x[last]) return lerp(c.x[last], c.torque_Nm[last], c.x[0] + 1.0, c.torque_Nm[0], p);
  std::size_t k = 0;
  while (k + 1 < last && c.x[k + 1] <= p) ++k;
  return lerp(c.x[k], c.torque_Nm[k], c.x[k + 1], c.torque_Nm[k + 1], p);
}

}  // namespace

double scripted_torque_Nm(const EffortScript& e, double t_s) noexcept {
  double tau = 0.0;
  if (e.time.count > 0) tau += time_curve(e.time, t_s);
  if (e.phase.count > 0 && t_s >= e.phase_start_s) {
    const double cycles = (t_s - e.phase_start_s) / e.period_s;
    double p = cycles - std::floor(cycles);
    if (p >= 1.0) p = 0.0;  // rounding of the floor at a cycle boundary
    tau += phase_curve(e.phase, p);
  }
  return tau;
}

}  // namespace llrr::sim
