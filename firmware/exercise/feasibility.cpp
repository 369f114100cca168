#include "firmware/exercise/feasibility.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "firmware/control/drive_model.h"
#include "firmware/exercise/exercise_player.h"
#include "firmware/exercise/joint_names.h"
#include "firmware/exercise/validation.h"
#include "sim/dynamics/rigid_model.h"

namespace llrr::firmware {
namespace {

constexpr int kStopSamples = 32;  // per soft stop, as validation.cpp samples it

// printf-style formatting into a std::string (pre-start check only, never in the loop).
template <typename... Args>
std::string format(const char* fmt, Args... args) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

struct Demand {
  Vec3 voltage_V = Vec3::Zero();
  Vec3 current_A = Vec3::Zero();
  Vec3 torque_Nm = Vec3::Zero();  // at the joint, friction included
};

// Inverse dynamics of links + drives, sample by sample along one continuous stretch of
// reference (restart() between stretches, so L di/dt is never taken across a jump).
class InverseDrive {
 public:
  explicit InverseDrive(const llrr::sim::RobotParams& robot)
      : model_(robot), drive_(DriveModel::from(robot)), band_rad_s_(robot.stiction_velocity_band_rad_s) {}

  void restart() noexcept { have_prev_ = false; }

  Demand at(const Sample3& m, double t_s) {
    llrr::sim::RigidTerms terms;
    model_.compute(m.pos, m.vel, terms);
    terms.M.diagonal() += drive_.reflected_inertia_kg_m2;
    // Everything but the Coulomb step is smooth along the plan (C2 positions, continuous jerk).
    const Vec3 smooth_Nm = terms.M * m.acc + terms.C_qd + terms.G + drive_.viscous_Nm_s.cwiseProduct(m.vel);
    Vec3 coulomb_Nm;
    for (Eigen::Index j = 0; j < 3; ++j) {
      // Inside the stiction band the direction of friction is not known: count it against the
      // drive (Fc; the breakaway Fs is 0.1 N m more on the paper's drives, i.e. 0.07 A).
      const double s = std::abs(m.vel[j]) >= band_rad_s_ ? (m.vel[j] > 0.0 ? 1.0 : -1.0)
                                                          : (smooth_Nm[j] >= 0.0 ? 1.0 : -1.0);
      coulomb_Nm[j] = drive_.coulomb_Nm[j] * s;
    }
    const Vec3 i_smooth_A = drive_.current_for_torque(smooth_Nm);
    Demand d;
    d.torque_Nm = smooth_Nm + coulomb_Nm;
    d.current_A = drive_.current_for_torque(d.torque_Nm);
    d.voltage_V = drive_.voltage_for(d.current_A, m.vel);
    if (have_prev_ && t_s > prev_t_s_) {
      d.voltage_V += drive_.inductance_H.cwiseProduct(i_smooth_A - prev_i_smooth_A_) / (t_s - prev_t_s_);
    }
    have_prev_ = true;
    prev_t_s_ = t_s;
    prev_i_smooth_A_ = i_smooth_A;
    return d;
  }

 private:
  llrr::sim::RigidModel model_;
  DriveModel drive_;
  double band_rad_s_;
  bool have_prev_ = false;
  double prev_t_s_ = 0.0;
  Vec3 prev_i_smooth_A_ = Vec3::Zero();
};

// Calls visit(sample, demand, t_s, stop_t0_s) for every point of the plan that `scope` covers
// (stop_t0_s < 0), then, if stops, for every point of a soft stop requested every dts along it.
// Returns the number of plan points visited.
template <typename Visit>
std::uint64_t walk(const ExercisePlayer& player, const llrr::sim::RobotParams& robot, const PlanScope& scope,
                   bool stops, double dt, double dts, Visit&& visit) {
  InverseDrive inv(robot);
  const std::uint64_t visited = for_each_grid_time(scope, dt, [&](std::int64_t i, double t, bool first) {
    if (first) {
      // A window resumes the plan: prime L di/dt with the grid point before it, as the
      // exhaustive walk has it.
      inv.restart();
      if (i > 0) {
        const double tp = static_cast<double>(i - 1) * dt;
        inv.at(player.nominal(tp), tp);
      }
    }
    const Sample3 m = player.nominal(t);
    visit(m, inv.at(m, t), t, -1.0);
  });
  if (!stops) return visited;
  for_each_grid_time(scope, dts, [&](std::int64_t, double t0, bool) {
    const Sample3 from = player.nominal(t0);
    const SoftStop stop = SoftStop::from_state(from, player.stop_settings());
    inv.restart();
    inv.at(from, t0);  // the stop starts from the plan's state: only for L di/dt
    for (int k = 1; k <= kStopSamples; ++k) {
      const double tau = stop.duration_s() * k / kStopSamples;
      const Sample3 m = stop.eval(tau);
      visit(m, inv.at(m, t0 + tau), t0 + tau, t0);
    }
  });
  return visited;
}

enum class Kind { kNonFinite, kTorque, kVoltage, kCurrent };

struct Failure {
  std::size_t joint = 0;
  Kind kind = Kind::kNonFinite;
  double ratio = 0.0;  // demand / limit: ranks points of the same joint and kind
  double t_s = 0.0;
  double stop_t0_s = -1.0;
  Sample3 at{};
  double voltage_V = 0.0;
  double current_A = 0.0;
  double torque_Nm = 0.0;
};

std::string phase(const ExercisePlayer& player, double t_s, double stop_t0_s) {
  if (stop_t0_s >= 0.0) return format("during a soft stop requested at t = %.3f s", stop_t0_s);
  if (t_s < player.soft_start_duration_s()) return "during the soft start from the measured pose";
  return "during the exercise";
}

std::string vec_text(const Vec3& v, int decimals) {
  return format("(%.*f, %.*f, %.*f)", decimals, v[0], decimals, v[1], decimals, v[2]);
}

// The demand at one walked grid point (index k: t = k * dt, the last clamped to the plan's end).
struct HeatPoint {
  std::int64_t index = 0;
  Vec3 current_A = Vec3::Zero();
};

struct Overheat {
  std::size_t joint = 0;
  double t_s = 0.0;  // player time; negative: during the hold before the plan
};

// The supervisor's winding estimate fed with the plan's currents: the hold at the first
// point's demand, then every grid step of the plan, forward Euler as the loop integrates it.
// A grid point the walk skipped (a middle copy) takes its current from the same phase of the
// first copy, which the walk covers whole: its first window is [0, first copy's end + margin].
std::optional<Overheat> predict_heat(const std::vector<HeatPoint>& walked, const PlanScope& scope, double dt,
                                     const WindingThermalSettings& settings, const llrr::sim::RobotParams& robot,
                                     double hold_s, std::array<double, 3>& peak_C) {
  std::array<WindingThermalEstimator, 3> est;
  for (std::size_t j = 0; j < 3; ++j) est[j].configure(settings, robot.drives[j].resistance_Ohm);
  std::optional<Overheat> over;
  auto heat = [&](const Vec3& i, double step_s, double t_s) {
    for (std::size_t j = 0; j < 3; ++j) {
      est[j].update(i[static_cast<Eigen::Index>(j)], step_s);
      if (!over && est[j].over()) over = Overheat{j, t_s};
    }
  };
  if (!walked.empty()) {
    if (hold_s > 0.0) {
      const auto steps = static_cast<std::int64_t>(std::ceil(hold_s / dt));
      for (std::int64_t k = 1; k <= steps && !over; ++k) {
        heat(walked.front().current_A, hold_s / static_cast<double>(steps), -hold_s + hold_s * static_cast<double>(k) / static_cast<double>(steps));
      }
    }
    const auto last = static_cast<std::int64_t>(std::ceil(scope.end_s / dt));
    const double period_s = scope.repeat_end_s - scope.repeat_begin_s;
    std::size_t cursor = 0;
    double t_prev = 0.0;
    for (std::int64_t i = 1; i <= last && !over; ++i) {
      const double t = std::min(scope.end_s, static_cast<double>(i) * dt);
      while (cursor + 1 < walked.size() && walked[cursor].index < i) ++cursor;
      const HeatPoint* p = &walked[cursor];
      if (p->index != i && scope.skips && period_s > 0.0 && t >= scope.repeat_begin_s) {
        const double tm = scope.repeat_begin_s + std::fmod(t - scope.repeat_begin_s, period_s);
        const auto im = static_cast<std::int64_t>(std::llround(tm / dt));
        const auto it = std::lower_bound(walked.begin(), walked.end(), im,
                                         [](const HeatPoint& h, std::int64_t k) { return h.index < k; });
        p = it == walked.end() ? &walked.back() : &*it;
      }
      heat(p->current_A, t - t_prev, t);
      t_prev = t;
    }
  }
  for (std::size_t j = 0; j < 3; ++j) peak_C[j] = est[j].peak_C();
  return over;
}

}  // namespace

std::array<JointDriveDemand, 3> drive_demand(const ExercisePlayer& player, const llrr::sim::RobotParams& robot,
                                             bool include_soft_stops, double sample_period_s,
                                             double stop_check_period_s, bool exhaustive) {
  std::array<JointDriveDemand, 3> out{};
  auto keep = [](DrivePeak& p, double value, double t_s, double stop_t0_s) {
    if (value > p.value || !std::isfinite(value)) p = DrivePeak{value, t_s, stop_t0_s};
  };
  ExerciseLimits grid;
  grid.sample_period_s = sample_period_s;
  grid.stop_check_period_s = stop_check_period_s;
  const PlanScope scope = validation_scope(player, grid, std::numeric_limits<double>::infinity(), exhaustive);
  walk(player, robot, scope, include_soft_stops, sample_period_s, stop_check_period_s,
       [&](const Sample3&, const Demand& d, double t_s, double stop_t0_s) {
         for (std::size_t j = 0; j < 3; ++j) {
           const auto e = static_cast<Eigen::Index>(j);
           keep(out[j].voltage_V, std::abs(d.voltage_V[e]), t_s, stop_t0_s);
           keep(out[j].current_A, std::abs(d.current_A[e]), t_s, stop_t0_s);
         }
       });
  return out;
}

std::optional<std::string> check_drive_feasibility(const ExercisePlayer& player, const llrr::sim::RobotParams& robot,
                                                   const DriveFeasibilityLimits& limits,
                                                   const std::string& posture_name,
                                                   const FeasibilityOptions& options) {
  const double u_max_V = limits.voltage_margin * limits.supply_V;
  std::optional<Failure> worst;
  // The first (joint, kind) that fails is the one reported, at its worst point.
  auto record = [&worst](const Failure& f) {
    if (worst && (worst->joint != f.joint || worst->kind != f.kind || !(f.ratio > worst->ratio))) return;
    worst = f;
  };
  // The plan only (soft start + exercise), not the soft stops: see feasibility.h.
  const ExerciseLimits grid;  // the validation's grid: 1 ms, stops every 5 ms
  const PlanScope scope = validation_scope(player, grid, options.until_s, options.exhaustive);
  std::vector<HeatPoint> walked;
  const double dt = grid.sample_period_s;
  const std::uint64_t visited = walk(player, robot, scope, false, grid.sample_period_s, grid.stop_check_period_s,
                                     [&](const Sample3& m, const Demand& d, double t_s, double stop_t0_s) {
    if (limits.winding) {
      const auto k = t_s >= scope.end_s ? static_cast<std::int64_t>(std::ceil(scope.end_s / dt))
                                        : static_cast<std::int64_t>(std::llround(t_s / dt));
      walked.push_back(HeatPoint{k, d.current_A});
    }
    for (std::size_t j = 0; j < 3; ++j) {
      const auto e = static_cast<Eigen::Index>(j);
      const double u = std::abs(d.voltage_V[e]);
      const double i = std::abs(d.current_A[e]);
      const double i_max_A = limits.current_margin * limits.current_max_A[j];
      const double tau = std::abs(d.torque_Nm[e]);
      Failure f{j, Kind::kNonFinite, std::numeric_limits<double>::infinity(), t_s, stop_t0_s, m,
                d.voltage_V[e], d.current_A[e], d.torque_Nm[e]};
      if (!std::isfinite(u) || !std::isfinite(i)) {
        record(f);
      } else if (!(tau <= limits.torque_max_Nm[j])) {
        f.kind = Kind::kTorque;
        f.ratio = tau / limits.torque_max_Nm[j];
        record(f);
      } else if (!(u <= u_max_V)) {
        f.kind = Kind::kVoltage;
        f.ratio = u / u_max_V;
        record(f);
      } else if (!(i <= i_max_A)) {
        f.kind = Kind::kCurrent;
        f.ratio = i / i_max_A;
        record(f);
      }
    }
  });
  if (options.plan_samples != nullptr) *options.plan_samples = visited;
  if (!worst && limits.winding) {
    std::array<double, 3> peak_C{};
    const std::optional<Overheat> hot =
        predict_heat(walked, scope, dt, *limits.winding, robot, options.hold_before_s, peak_C);
    if (options.peak_winding_C != nullptr) *options.peak_winding_C = peak_C;
    if (!hot) return std::nullopt;
    const WindingThermalSettings& w = *limits.winding;
    const std::string when = hot->t_s < 0.0 ? std::string("during the hold before the exercise")
                                            : format("at t = %.1f s %s", hot->t_s, phase(player, hot->t_s, -1.0).c_str());
    return format("exercise '%s' would overheat the %s motor in the %s posture: its winding estimate (the board's "
                  "motor_thermal, from %.0f C) reaches the %.0f C trip (winding limit %.0f C - %.0f K margin) ",
                  player.name().c_str(), kJointNames[hot->joint], posture_name.c_str(), w.ambient_C, w.trip_C(),
                  w.winding_limit_C, w.margin_K) +
           when + "; a shorter, slower or smaller exercise heats less";
  }
  if (!worst) return std::nullopt;

  const Failure& f = *worst;
  const char* joint = kJointNames[f.joint];
  const std::string head = format("exercise '%s' is beyond the %s drive in the %s posture: ", player.name().c_str(),
                                  joint, posture_name.c_str());
  const std::string where =
      format(" at t = %.3f s %s (model q = %s rad, qd = %s rad/s, qdd = %s rad/s^2)", f.t_s,
             phase(player, f.t_s, f.stop_t0_s).c_str(), vec_text(f.at.pos, 3).c_str(), vec_text(f.at.vel, 3).c_str(),
             vec_text(f.at.acc, 2).c_str());
  const double i_max_A = limits.current_margin * limits.current_max_A[f.joint];
  switch (f.kind) {
    case Kind::kNonFinite:
      return head + "the required drive voltage or current is not finite" + where;
    case Kind::kTorque:
      return head + format("it needs %.2f N m, above its torque cap of %g N m (limits.%s.torque_max_Nm, or the "
                           "patient profile's)",
                           std::abs(f.torque_Nm), limits.torque_max_Nm[f.joint], joint) +
             where + "; a slower or smaller exercise needs less";
    case Kind::kVoltage:
      return head + format("it needs %.1f V (limit %.0f %% of the %g V supply = %.1f V) and %.1f A", std::abs(f.voltage_V),
                           100.0 * limits.voltage_margin, limits.supply_V, u_max_V, std::abs(f.current_A)) +
             where + "; a slower or smaller exercise needs less";
    case Kind::kCurrent:
      return head + format("it needs %.1f A (limit %.0f %% of the %s current limit %g A = %.1f A) and %.1f V",
                           std::abs(f.current_A), 100.0 * limits.current_margin, joint,
                           limits.current_max_A[f.joint], i_max_A, std::abs(f.voltage_V)) +
             where;
  }
  return head + "it does not fit the drives";
}

}  // namespace llrr::firmware
