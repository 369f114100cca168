#include "firmware/trajectory/soft_stop.h"

#include <algorithm>
#include <cmath>

namespace llrr::firmware {
namespace {

// One joint's free-end quartic over T from (p0, v0, a0): v(T) = a(T) = 0 and no fifth-order
// term give c3 = -v0 / T^2 - 2 a0 / (3 T), c4 = (v0 + a0 T / 2) / (2 T^3).
struct Quartic {
  double p0, v0, a0, T, c3, c4;
  Quartic(double p, double v, double a, double t) noexcept
      : p0(p), v0(v), a0(a), T(t), c3(-v / (t * t) - 2.0 * a / (3.0 * t)), c4((v + 0.5 * a * t) / (2.0 * t * t * t)) {}
  double pos(double t) const noexcept { return p0 + t * (v0 + t * (0.5 * a0 + t * (c3 + t * c4))); }
  double vel(double t) const noexcept { return v0 + t * (a0 + t * (3.0 * c3 + t * 4.0 * c4)); }
  double acc(double t) const noexcept { return a0 + t * (6.0 * c3 + t * 12.0 * c4); }
  double end() const noexcept { return p0 + 0.5 * v0 * T + a0 * T * T / 12.0; }
  // The largest |acc| over [0, T]: a quadratic in t with a(T) = 0, so its start or its vertex.
  double peak_acc() const noexcept {
    double peak = std::fabs(a0);
    if (c4 != 0.0) {
      const double tv = -c3 / (4.0 * c4);
      if (tv > 0.0 && tv < T) peak = std::fmax(peak, std::fabs(acc(tv)));
    }
    return peak;
  }
};

// Samples of the predicted-crossing envelope q + qd * brake_time along the stop. Its extremes
// are roots of a cubic; 32 samples of a smooth quartic are within a small fraction of the
// slack kept from the hard limit (the unit tests bound the error).
constexpr int kEnvelopeSamples = 32;
constexpr int kBisections = 48;

// Whether joint j's stop over T stays inside its bound: the path (exactly: v = (1 - s)^2
// (v0 + (2 v0 + a0 T) s), s = t / T, so the only interior extreme is at s = -v0 / (2 v0 + a0 T))
// and, when it starts inside, the envelope q + qd * brake_time.
// A joint that begins beyond its bound must not go further, but may come back.
bool fits(const Quartic& q, const SoftStopJointBound& b) noexcept {
  const double lo = std::fmin(b.min_rad, q.p0), hi = std::fmax(b.max_rad, q.p0);
  auto inside = [lo, hi](double x) { return x >= lo && x <= hi; };
  if (!inside(q.end())) return false;
  const double den = 2.0 * q.v0 + q.a0 * q.T;
  if (den != 0.0) {
    const double s = -q.v0 / den;
    if (s > 0.0 && s < 1.0 && !inside(q.pos(s * q.T))) return false;
  }
  const double plo = std::fmin(b.predict_min_rad, q.p0), phi = std::fmax(b.predict_max_rad, q.p0);
  auto predicted_inside = [plo, phi](double x) { return x >= plo && x <= phi; };
  if (b.brake_time_s > 0.0 && predicted_inside(q.p0 + q.v0 * b.brake_time_s)) {
    for (int i = 1; i <= kEnvelopeSamples; ++i) {
      const double t = q.T * i / kEnvelopeSamples;
      if (!predicted_inside(q.pos(t) + q.vel(t) * b.brake_time_s)) return false;
    }
  }
  return true;
}

// The longest T in (0, T_max] at which joint j's stop fits (shorter stops travel less), or 0
// when none does (the stop begins beyond the bound already).
double longest_fit(const Sample1& s, const SoftStopJointBound& b, double T_max) noexcept {
  if (fits(Quartic(s.pos, s.vel, s.acc, T_max), b)) return T_max;
  double lo = 1e-6 * T_max, hi = T_max;
  if (!fits(Quartic(s.pos, s.vel, s.acc, lo), b)) return 0.0;
  for (int i = 0; i < kBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    (fits(Quartic(s.pos, s.vel, s.acc, mid), b) ? lo : hi) = mid;
  }
  return lo;
}

double budget(const SoftStopJointBound& b, double vel, double acc) noexcept {
  const double dir = vel != 0.0 ? vel : acc;
  if (dir > 0.0) return b.budget_up_Nm;
  if (dir < 0.0) return b.budget_down_Nm;
  return std::fmin(b.budget_up_Nm, b.budget_down_Nm);
}

double coriolis_bound_Nm(const SoftStopJointBound& b, const Vec3& vel) noexcept {
  double c = 0.0;
  for (std::size_t k = 0; k < 3; ++k) {
    for (std::size_t l = 0; l < 3; ++l) {
      c += b.coriolis_kg_m2[3 * k + l] * std::fabs(vel[static_cast<Eigen::Index>(k)]) *
           std::fabs(vel[static_cast<Eigen::Index>(l)]);
    }
  }
  return c;
}

// Whether every actuator can carry a common stop over T: for each joint, the torque its own
// deceleration and the others' need through the inertia bounds, plus the Coriolis bound at the
// start speeds (they only fall during the stop), within its braking budget.
bool actuators_carry(const Sample3& at, const SoftStopLimits& lim, double T) noexcept {
  std::array<double, 3> peak{};
  for (std::size_t k = 0; k < 3; ++k) {
    const Sample1 s = joint_of(at, k);
    peak[k] = Quartic(s.pos, s.vel, s.acc, T).peak_acc();
  }
  for (std::size_t j = 0; j < 3; ++j) {
    const SoftStopJointBound& b = lim.joint[j];
    const Sample1 s = joint_of(at, j);
    // A joint the stop holds at rest has nothing to brake: its torque is its hold's, which a
    // shorter stop of the others changes only through the couplings (see the README).
    if (s.vel == 0.0 && s.acc == 0.0) continue;
    double need = coriolis_bound_Nm(b, at.vel);
    for (std::size_t k = 0; k < 3; ++k) need += b.inertia_kg_m2[k] * peak[k];
    if (!(need <= budget(b, s.vel, s.acc))) return false;
  }
  return true;
}

// The shortest common T in (0, T_max] the actuators carry; T_max when even that is too short
// (a stop is never made longer than the nominal one: the supervisor's stop_time_s bounds it).
double shortest_carried(const Sample3& at, const SoftStopLimits& lim, double T_max) noexcept {
  if (!actuators_carry(at, lim, T_max)) return T_max;
  double lo = 0.0, hi = T_max;
  for (int i = 0; i < kBisections; ++i) {
    const double mid = 0.5 * (lo + hi);
    (actuators_carry(at, lim, mid) ? hi : lo) = mid;
  }
  return hi;
}

Quintic quartic_stop(const Sample1& start, double T) noexcept {
  const double end_pos = start.pos + 0.5 * start.vel * T + start.acc * T * T / 12.0;
  return Quintic::from_boundary(start, {end_pos, 0.0, 0.0}, T);
}

}  // namespace

SoftStop SoftStop::from_state(const Sample3& at, const SoftStopSettings& settings) noexcept {
  SoftStop s;
  const double v_max = at.vel.cwiseAbs().maxCoeff();
  const double T_nominal = std::max(settings.min_duration_s, 1.5 * v_max / settings.deceleration_rad_s2);
  std::array<double, 3> T{T_nominal, T_nominal, T_nominal};
  const SoftStopLimits& lim = settings.limits;
  if (lim.active) {
    std::array<double, 3> fit{};
    double common = T_nominal;
    for (std::size_t j = 0; j < 3; ++j) {
      fit[j] = longest_fit(joint_of(at, j), lim.joint[j], T_nominal);
      common = std::fmin(common, fit[j]);
    }
    if (common < T_nominal) {
      // Harder for all, together, as far as every actuator carries it ...
      common = std::fmax(common, shortest_carried(at, lim, T_nominal));
      for (std::size_t j = 0; j < 3; ++j) {
        const Sample1 sj = joint_of(at, j);
        T[j] = common;
        // ... and a joint that cannot stop inside its bound even then ends at it, sooner,
        // and holds; one that began beyond it already stops in the common time.
        if (fit[j] > 0.0 && !fits(Quartic(sj.pos, sj.vel, sj.acc, common), lim.joint[j])) T[j] = fit[j];
      }
    }
  }
  s.duration_s_ = std::max({T[0], T[1], T[2]});
  for (std::size_t j = 0; j < 3; ++j) s.joint_[j] = quartic_stop(joint_of(at, j), T[j]);
  return s;
}

double SoftStop::max_duration_s(double max_speed_rad_s, const SoftStopSettings& settings) noexcept {
  return std::max(settings.min_duration_s, 1.5 * max_speed_rad_s / settings.deceleration_rad_s2);
}

double SoftStop::deceleration_bound_rad_s2(const SoftStopLimits& limits, std::size_t j, const Vec3& vel) noexcept {
  const SoftStopJointBound& b = limits.joint[j];
  const double v = vel[static_cast<Eigen::Index>(j)];
  return (budget(b, v, 0.0) - coriolis_bound_Nm(b, vel)) / b.inertia_kg_m2[j];
}

Sample3 SoftStop::eval(double tau_s) const noexcept {
  Sample3 out;
  for (std::size_t j = 0; j < 3; ++j) set_joint(out, j, joint_[j].eval(tau_s));
  return out;
}

}  // namespace llrr::firmware
