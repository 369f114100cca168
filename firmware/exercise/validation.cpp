#include "firmware/exercise/validation.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "firmware/exercise/exercise_player.h"
#include "firmware/exercise/joint_names.h"
#include "firmware/exercise/peak_refiner.h"

namespace llrr::firmware {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr int kStopSamples = 32;

// printf-style formatting into a std::string (validation only, never in the loop).
template <typename... Args>
std::string format(const char* fmt, Args... args) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

enum class Kind { kNonFinite, kPosition, kVelocity, kAcceleration };

// One point beyond a limit; `excess` ranks points of the same joint and kind (the worst one
// is reported: the furthest the exercise would go, not merely the first sample past the line).
struct Violation {
  std::size_t joint = 0;
  Kind kind = Kind::kNonFinite;
  double excess = 0.0;
  double t_s = 0.0;
  Sample3 at{};
  std::string phase;
};

class Checker {
 public:
  Checker(const ExercisePlayer& p, const ExerciseLimits& l) : player_(p), limits_(l) {}

  // Records the worst violation of the (joint, kind) that failed first.
  void check(const Sample3& m, double t_s, const char* phase_fmt, double phase_arg = 0.0) {
    for (std::size_t j = 0; j < 3; ++j) {
      const JointExerciseLimits& lim = limits_.joint[j];
      if (!std::isfinite(m.pos[j]) || !std::isfinite(m.vel[j]) || !std::isfinite(m.acc[j])) {
        record(j, Kind::kNonFinite, 0.0, m, t_s, phase_fmt, phase_arg);
      } else if (!(m.pos[j] >= lim.min_rad && m.pos[j] <= lim.max_rad)) {
        record(j, Kind::kPosition, std::max(lim.min_rad - m.pos[j], m.pos[j] - lim.max_rad), m, t_s, phase_fmt,
               phase_arg);
      } else if (!(std::abs(m.vel[j]) <= lim.max_velocity_rad_s)) {
        record(j, Kind::kVelocity, std::abs(m.vel[j]) - lim.max_velocity_rad_s, m, t_s, phase_fmt, phase_arg);
      } else if (!(std::abs(m.acc[j]) <= lim.max_acceleration_rad_s2)) {
        record(j, Kind::kAcceleration, std::abs(m.acc[j]) - lim.max_acceleration_rad_s2, m, t_s, phase_fmt,
               phase_arg);
      }
    }
  }

  bool failed() const { return worst_.has_value(); }

  std::string phase_fmt_at(double t_s) const {
    if (t_s <= 0.0) return "at the measured start pose";
    if (t_s < player_.soft_start_duration_s()) return "during the soft start from the measured pose";
    return "during the exercise";
  }

  std::string message() const {
    const Violation& v = *worst_;
    const std::size_t j = v.joint;
    const std::size_t qn = j + 1;
    const JointExerciseLimits& lim = limits_.joint[j];
    const Sample3& m = v.at;
    const Sample3 a = player_.posture().to_anatomical(m);
    const char* phase = v.phase.c_str();
    const std::string head = "exercise '" + player_.name() + "' (" + player_.source() + "): ";
    switch (v.kind) {
      case Kind::kNonFinite:
        return head + format("the %s reference is not finite (q%zu = %g rad) at t = %.3f s %s (is the measured "
                             "start pose valid?)",
                             kJointNames[j], qn, m.pos[j], v.t_s, phase);
      case Kind::kPosition: {
        const double a_lo = anatomical_limit(j, lim.min_rad);
        const double a_hi = anatomical_limit(j, lim.max_rad);
        return head + format("%s reaches %.1f° %s (model q%zu = %.3f rad) at t = %.3f s %s, beyond the position "
                             "soft limit q%zu in [%.3f, %.3f] rad (%s %s %.1f° to %.1f° in the %s posture)",
                             kJointNames[j], a.pos[j] * kRadToDeg, kAnatomicalMotionNames[j], qn, m.pos[j], v.t_s,
                             phase, qn, lim.min_rad, lim.max_rad, kJointNames[j], kAnatomicalMotionNames[j],
                             std::min(a_lo, a_hi) * kRadToDeg, std::max(a_lo, a_hi) * kRadToDeg,
                             player_.posture().name());
      }
      case Kind::kVelocity:
        return head + format("%s speed %.1f °/s (model q%zu velocity %.3f rad/s) at t = %.3f s %s exceeds the "
                             "velocity limit %.1f °/s (%.3f rad/s)%s",
                             kJointNames[j], std::abs(m.vel[j]) * kRadToDeg, qn, m.vel[j], v.t_s, phase,
                             lim.max_velocity_rad_s * kRadToDeg, lim.max_velocity_rad_s, speed_hint().c_str());
      case Kind::kAcceleration:
        return head + format("%s acceleration %.0f °/s² (model q%zu %.2f rad/s²) at t = %.3f s %s exceeds the "
                             "acceleration cap %.0f °/s² (%.2f rad/s²: limits.%s.acceleration_max_deg_s2, or the "
                             "patient profile's; the controllers feed forward no more)",
                             kJointNames[j], std::abs(m.acc[j]) * kRadToDeg, qn, m.acc[j], v.t_s, phase,
                             lim.max_acceleration_rad_s2 * kRadToDeg, lim.max_acceleration_rad_s2, kJointNames[j]);
    }
    return head + "does not fit the limits";
  }

 private:
  void record(std::size_t j, Kind kind, double excess, const Sample3& m, double t_s, const char* phase_fmt,
              double phase_arg) {
    if (worst_ && (worst_->joint != j || worst_->kind != kind)) return;
    // Ties within rounding keep the earliest point (the same peak recurs in every copy).
    if (worst_ && !(excess > worst_->excess + 1e-12 * (1.0 + std::abs(worst_->excess)))) return;
    worst_ = Violation{j, kind, excess, t_s, m, format(phase_fmt, phase_arg)};
  }

  double anatomical_limit(std::size_t j, double q_rad) const {
    const Posture& p = player_.posture();
    return p.jacobian_diagonal()[j] * (q_rad - p.offset_rad()[j]);
  }

  std::string speed_hint() const {
    if (player_.type() != ExerciseType::kCpm) return "";
    return format("; a CPM sweep peaks at %.3f x speed_deg_s, the mean speed", kMinJerkPeakSpeedFactor);
  }

  const ExercisePlayer& player_;
  const ExerciseLimits& limits_;
  std::optional<Violation> worst_;
};

}  // namespace

PlanScope validation_scope(const ExercisePlayer& player, const ExerciseLimits& limits, double until_s,
                           bool exhaustive) {
  const double margin_s = 2.0 * std::max(limits.sample_period_s, limits.stop_check_period_s);
  return plan_scope(player.duration_s(), player.repetition(), until_s, margin_s, exhaustive);
}

std::optional<std::string> validate(const ExercisePlayer& player, const ExerciseLimits& limits,
                                    const ValidationOptions& options) {
  ValidationWork local;
  ValidationWork& work = options.work != nullptr ? *options.work : local;
  work = {};
  Checker checker(player, limits);
  const PlanScope scope = validation_scope(player, limits, options.until_s, options.exhaustive);
  // The first copy stands for the skipped ones: its peaks between samples are found too.
  auto in_first_copy = [&scope](double t, double dt) {
    return scope.skips && t >= scope.repeat_begin_s - dt && t <= scope.repeat_end_s + dt;
  };
  PeakRefiner refiner;
  const double dt = limits.sample_period_s;
  auto plan_at = [&player](double t) { return watched_of(player.nominal(t)); };
  auto check_plan = [&](double t) { checker.check(player.nominal(t), t, checker.phase_fmt_at(t).c_str()); };
  work.plan_samples = for_each_grid_time(scope, dt, [&](std::int64_t, double t, bool) {
    const Sample3 m = player.nominal(t);
    checker.check(m, t, checker.phase_fmt_at(t).c_str());
    if (in_first_copy(t, dt)) work.refined_samples += refiner.feed(t, watched_of(m), plan_at, check_plan);
  });
  if (checker.failed()) return checker.message();
  // Only once the plan itself fits: a soft stop requested at any moment must fit as well.
  auto stop_from = [&player](double t0) { return SoftStop::from_state(player.nominal(t0), player.stop_settings()); };
  auto stop_at = [&](double t0) {
    const SoftStop stop = stop_from(t0);
    Watched w = watched_of(stop.eval(0.0));
    for (int k = 1; k <= kStopSamples; ++k) w = max_of(w, watched_of(stop.eval(stop.duration_s() * k / kStopSamples)));
    return w;
  };
  auto check_stop = [&](double t0) {
    const SoftStop stop = stop_from(t0);
    for (int k = 1; k <= kStopSamples; ++k) {
      const double tau = stop.duration_s() * k / kStopSamples;
      checker.check(stop.eval(tau), t0 + tau, "during a soft stop requested at t = %.3f s", t0);
    }
  };
  const double dts = limits.stop_check_period_s;
  refiner.reset();
  std::uint64_t refined_stops = 0;
  work.stops = for_each_grid_time(scope, dts, [&](std::int64_t, double t0, bool) {
    check_stop(t0);
    if (in_first_copy(t0, dts)) refined_stops += refiner.feed(t0, stop_at(t0), stop_at, check_stop);
  });
  work.refined_samples += refined_stops * static_cast<std::uint64_t>(kStopSamples);
  work.stop_samples = work.stops * static_cast<std::uint64_t>(kStopSamples);
  if (checker.failed()) return checker.message();
  return std::nullopt;
}

}  // namespace llrr::firmware
