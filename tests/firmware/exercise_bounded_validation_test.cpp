// Validation walks only the first and the last copy of a repeating plan (plan_windows.h). These
// tests hold it to the exhaustive walk over every repetition, which it replaces: the same
// verdict and the same message on the built-ins and on randomized and edge-case exercises, and
// a cost (points evaluated, not time) that does not grow with the repetitions.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <regex>

#include "firmware/exercise/builtin_exercises.h"
#include "firmware/exercise/exercise.h"
#include "firmware/exercise/exercise_player.h"
#include "firmware/exercise/feasibility.h"
#include "firmware/exercise/validation.h"

namespace llrr::firmware {
namespace {

using ::testing::HasSubstr;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kInf = std::numeric_limits<double>::infinity();

// Builds the player without refusing it (every kinematic limit open; the soft start and stop
// settings are the ones under test, as they shape the plan), so both walks see the same plan.
std::unique_ptr<ExercisePlayer> build(const Exercise& ex, const Posture& posture, const ExerciseLimits& limits,
                                      const Vec3& start) {
  ExerciseLimits open = limits;
  for (JointExerciseLimits& j : open.joint) j = {-1e6, 1e6, kInf, kInf};
  return compile_exercise(ex, posture, open, start);
}

struct Both {
  std::optional<std::string> bounded, exhaustive;
  ValidationWork bounded_work, exhaustive_work;
};

Both validate_both(const ExercisePlayer& p, const ExerciseLimits& limits, double until_s = kInf) {
  Both b;
  b.bounded = validate(p, limits, {until_s, false, &b.bounded_work});
  b.exhaustive = validate(p, limits, {until_s, true, &b.exhaustive_work});
  return b;
}

// The messages name the worst point of the first failing limit. Both walks see the same shape
// of every copy, but the exhaustive one samples later copies at other phases and the bounded
// one finds the first copy's peaks between samples: the worst value and its time may differ
// (in the last digits) when it lies in the repeating part. The rest must be the same: the
// exercise, the joint, the limit, the phase.
std::string without_numbers(const std::string& m) {
  return std::regex_replace(m, std::regex("-?[0-9]+(\\.[0-9]+)?"), "#");
}

// "at t = T s" (a plan point) or "requested at t = T0 s" (a soft stop): the time to classify.
double reported_time(const std::string& m) {
  std::smatch s;
  if (std::regex_search(m, s, std::regex("requested at t = ([0-9.]+) s"))) return std::stod(s[1]);
  if (std::regex_search(m, s, std::regex("at t = ([0-9.]+) s"))) return std::stod(s[1]);
  return -1.0;
}

void expect_same_verdict(const Both& b, const std::string& what) {
  ASSERT_EQ(b.bounded.has_value(), b.exhaustive.has_value())
      << what << "\nbounded: " << b.bounded.value_or("<fits>") << "\nexhaustive: " << b.exhaustive.value_or("<fits>");
  if (b.bounded) {
    EXPECT_EQ(without_numbers(*b.bounded), without_numbers(*b.exhaustive)) << what;
  }
}

// Peaks measured by sampling the plan densely here (not by the validator): limits are set
// around them so that randomized cases refuse and accept in about equal measure.
struct Peaks {
  Vec3 qmin = Vec3::Constant(kInf), qmax = Vec3::Constant(-kInf), vmax = Vec3::Zero(), amax = Vec3::Zero();
};
Peaks peaks_of(const ExercisePlayer& p, double t0, double t1) {
  Peaks k;
  for (double t = t0; t <= t1; t += 2e-4) {
    const Sample3 s = p.nominal(t);
    k.qmin = k.qmin.cwiseMin(s.pos);
    k.qmax = k.qmax.cwiseMax(s.pos);
    k.vmax = k.vmax.cwiseMax(s.vel.cwiseAbs());
    k.amax = k.amax.cwiseMax(s.acc.cwiseAbs());
  }
  return k;
}

TEST(BoundedValidation, BuiltinsAgreeWithTheExhaustiveWalk) {
  for (const Posture& posture : {Posture::supine(), Posture::seated(), Posture::standing()}) {
    const ExerciseLimits limits = default_exercise_limits(posture);
    for (const BuiltinExercise& b : builtin_exercises()) {
      for (const Vec3& a : {Vec3(0, 0, 0), Vec3(10 * kDeg, 20 * kDeg, -5 * kDeg), Vec3(-30 * kDeg, 0, 40 * kDeg)}) {
        const auto p = build(load_exercise(b.name), posture, limits, posture.to_model_rad(a));
        expect_same_verdict(validate_both(*p, limits), std::string(b.name) + " " + posture.name());
      }
    }
  }
}

// Exercises with 3..7 repetitions (so a middle copy is skipped) and limits drawn around the
// exercise's own peaks: position, speed, acceleration, soft start and soft stop refusals all
// occur; whatever the exhaustive walk refuses, the bounded one refuses with the same message.
TEST(BoundedValidation, RandomizedExercisesAgreeWithTheExhaustiveWalk) {
  std::mt19937 rng(20261215);
  auto u = [&rng](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  const Posture posture = Posture::supine();
  int refused = 0, accepted = 0, skipped_work = 0;
  for (int n = 0; n < 240; ++n) {
    Exercise ex;
    if (n % 3 == 2) {
      ex = load_exercise("gait");
      ex.gait.period_s = u(0.8, 3.0);
      ex.gait.cycles = 3 + n % 4;
      ex.gait.amplitude_scale = u(0.2, 1.0);
    } else {
      ex.name = "random-cpm";
      ex.source = "test";
      ex.cpm.joint = static_cast<std::size_t>(n % 3);
      ex.cpm.from_rad = u(-10, 30) * kDeg;
      ex.cpm.to_rad = ex.cpm.from_rad + u(5, 50) * kDeg * (n % 2 == 0 ? 1.0 : -1.0);
      ex.cpm.speed_rad_s = u(5, 80) * kDeg;
      ex.cpm.repetitions = 3 + n % 5;
      ex.cpm.hold_s = n % 4 == 0 ? 0.0 : u(0.0, 1.0);
    }
    ExerciseLimits limits = default_exercise_limits(posture);
    limits.stop = {u(2.0, 30.0), u(0.1, 0.5)};
    limits.start_speed_rad_s = u(5, 40) * kDeg;
    const Vec3 start = posture.to_model_rad(Vec3(u(-5, 5), u(0, 20), u(-10, 10)) * kDeg);
    const auto probe = build(ex, posture, limits, start);
    const Peaks k = peaks_of(*probe, 0.0, probe->duration_s());
    // One limit of one joint drawn close to its peak, the rest left at their defaults.
    const auto j = static_cast<std::size_t>(u(0, 3));
    switch (n % 4) {
      case 0:
        limits.joint[j].max_rad = k.qmax[j] + u(-2, 2) * kDeg;
        limits.joint[j].min_rad = std::min(limits.joint[j].min_rad, k.qmin[j] - 1.0);
        break;
      case 1: limits.joint[j].max_velocity_rad_s = std::max(1e-3, k.vmax[j] * u(0.9, 1.1)); break;
      case 2: limits.joint[j].max_acceleration_rad_s2 = std::max(1e-3, k.amax[j] * u(0.9, 1.1)); break;
      default:  // a gentle brake that overshoots a limit drawn just beyond the plan
        limits.stop = {u(0.5, 3.0), u(0.3, 1.0)};
        limits.joint[j].max_rad = k.qmax[j] + u(0, 3) * kDeg;
        limits.joint[j].min_rad = k.qmin[j] - u(0, 3) * kDeg;
        break;
    }
    const auto p = build(ex, posture, limits, start);
    const Both b = validate_both(*p, limits);
    expect_same_verdict(b, "case " + std::to_string(n));
    (b.exhaustive ? refused : accepted) += 1;
    if (b.bounded_work.plan_samples < b.exhaustive_work.plan_samples) ++skipped_work;
  }
  // The draw exercises both outcomes, and the bounded walk really skips work.
  EXPECT_GT(refused, 60);
  EXPECT_GT(accepted, 40);
  EXPECT_GT(skipped_work, 200);
}

// Where a gait's fade-out differs from every other part of the plan, a limit only it breaks.
// Returns the joint and which quantity (0 speed, 1 acceleration) has the largest such lead.
struct FadeOutOnly {
  std::size_t joint = 0;
  int quantity = 0;
  double other = 0.0, fade_out = 0.0;
};
FadeOutOnly fade_out_only(const ExercisePlayer& p, const PlanRepetition& rep) {
  const double last_copy_end = rep.start_s + rep.count * rep.period_s;
  const Peaks before = peaks_of(p, 0.0, last_copy_end);
  const Peaks after = peaks_of(p, last_copy_end, p.duration_s());
  FadeOutOnly best;
  double lead = 0.0;
  for (std::size_t j = 0; j < 3; ++j) {
    for (int q = 0; q < 2; ++q) {
      const double o = q == 0 ? before.vmax[j] : before.amax[j];
      const double f = q == 0 ? after.vmax[j] : after.amax[j];
      if (f / o > lead) {
        lead = f / o;
        best = {j, q, o, f};
      }
    }
  }
  return best;
}

// A knee held near 40 deg with a small wave, falling at mid-period: fading in and out moves it
// 40 deg in one period, and the fade-out (envelope falling while the wave falls) is the
// fastest part of the plan, faster than any full period.
const char* kFadeGait = R"(name: fade
type: gait
period_s: 2.0
cycles: 10
curves:
  hip: {phase_pct: [0, 25, 50, 75], angle_deg: [0, 2, 0, -2]}
  knee: {phase_pct: [0, 25, 50, 75], angle_deg: [40, 50, 40, 30]}
  ankle: {phase_pct: [0, 25, 50, 75], angle_deg: [0, 2, 0, -2]}
)";

TEST(BoundedValidation, AViolationOnlyInTheFadeOutOfTheLastCopyIsCaught) {
  const Posture posture = Posture::supine();
  ExerciseLimits limits = default_exercise_limits(posture);
  const auto p = build(load_exercise_string(kFadeGait, "fade.yaml"), posture, limits,
                       posture.to_model_rad(Vec3::Zero()));
  const PlanRepetition rep = p->repetition();
  ASSERT_EQ(rep.count, 10);
  const FadeOutOnly f = fade_out_only(*p, rep);
  ASSERT_GT(f.fade_out, 1.02 * f.other) << "the fade-out leads nowhere: pick another case";
  const double limit = 0.5 * (f.other + f.fade_out);
  (f.quantity == 0 ? limits.joint[f.joint].max_velocity_rad_s : limits.joint[f.joint].max_acceleration_rad_s2) = limit;
  const Both b = validate_both(*p, limits);
  ASSERT_TRUE(b.exhaustive.has_value());
  expect_same_verdict(b, "fade-out only");
  EXPECT_EQ(*b.bounded, *b.exhaustive);  // outside the repeating part even the times agree
  EXPECT_GT(reported_time(*b.bounded), rep.start_s + rep.count * rep.period_s);
  // Cut short before the fade-out (--duration), nothing that will run breaks the limit.
  const double until = rep.start_s + (rep.count - 2) * rep.period_s;
  const Both cut = validate_both(*p, limits, until);
  EXPECT_EQ(cut.bounded, std::nullopt);
  EXPECT_EQ(cut.exhaustive, std::nullopt);
}

TEST(BoundedValidation, ASoftStopOnlyFromTheLastCopyOrLaterIsCaught) {
  // A brake so gentle that stopping from the gait overshoots: find a joint whose stops from
  // the fade-out travel further than any stop from before it, and put the limit in between.
  const Posture posture = Posture::supine();
  ExerciseLimits limits = default_exercise_limits(posture);
  limits.stop = {1.0, 0.5};
  const auto p = build(load_exercise_string(kFadeGait, "fade.yaml"), posture, limits,
                       posture.to_model_rad(Vec3::Zero()));
  const PlanRepetition rep = p->repetition();
  const double last_copy_end = rep.start_s + rep.count * rep.period_s;
  Vec3 before = Vec3::Constant(-kInf), after = Vec3::Constant(-kInf);
  for (double t0 = 0.0; t0 <= p->duration_s(); t0 += 1e-3) {
    const SoftStop s = SoftStop::from_state(p->nominal(t0), limits.stop);
    for (double tau = 0.0; tau <= s.duration_s(); tau += s.duration_s() / 64) {
      Vec3& m = t0 < last_copy_end ? before : after;
      m = m.cwiseMax(s.eval(tau).pos);
    }
  }
  const Peaks plan = peaks_of(*p, 0.0, p->duration_s());
  std::size_t j = 3;
  for (std::size_t k = 0; k < 3; ++k) {
    if (after[k] > before[k] + 0.2 * kDeg && after[k] > plan.qmax[k] + 0.2 * kDeg) j = k;
  }
  ASSERT_LT(j, 3u) << "no joint overshoots only when stopped from the fade-out: pick another case";
  limits.joint[j].max_rad = std::max(before[j], plan.qmax[j]) + 0.1 * kDeg;
  limits.joint[j].min_rad = plan.qmin[j] - 1.0;
  const Both b = validate_both(*p, limits);
  ASSERT_TRUE(b.exhaustive.has_value());
  expect_same_verdict(b, "stop from the fade-out");
  EXPECT_THAT(*b.bounded, HasSubstr("during a soft stop requested at t = "));
  EXPECT_GT(reported_time(*b.bounded), last_copy_end - 0.01);
}

TEST(BoundedValidation, AViolationOnlyInTheSoftStartIsCaught) {
  const Posture posture = Posture::supine();
  Exercise ex = load_exercise("cpm-knee");
  ex.cpm.repetitions = 50;
  // The soft start from a bent knee is the fastest move: a limit only it breaks.
  ExerciseLimits limits = default_exercise_limits(posture);
  limits.start_speed_rad_s = 40 * kDeg;
  limits.start_min_duration_s = 0.0;
  const Vec3 bent = posture.to_model_rad(Vec3(0, 100 * kDeg, 0));
  const auto p = build(ex, posture, limits, bent);
  limits.joint[1].max_velocity_rad_s = 60 * kDeg;  // the sweeps peak at 56.25 deg/s, the start at 75
  const Both b = validate_both(*p, limits);
  ASSERT_TRUE(b.exhaustive.has_value());
  EXPECT_EQ(*b.bounded, *b.exhaustive);
  EXPECT_THAT(*b.bounded, HasSubstr("during the soft start"));
}

// A cycle that is not a whole number of milliseconds: later repetitions are sampled at other
// phases, and one of them lands closer to the peak speed than any sample of the first. A limit
// between the two is caught by the exhaustive walk in a later repetition, and by the bounded
// one at the first repetition's peak, found between its samples.
TEST(BoundedValidation, APeakBetweenTheFirstCopysSamplesIsCaught) {
  const Posture posture = Posture::supine();
  Exercise ex = load_exercise("cpm-knee");
  ex.cpm.speed_rad_s = 29.7 * kDeg;  // 2.0202... s a sweep
  ex.cpm.hold_s = 0.0;
  ex.cpm.repetitions = 40;
  ExerciseLimits limits = default_exercise_limits(posture);
  const auto p = build(ex, posture, limits, posture.to_model_rad(Vec3::Zero()));
  const PlanRepetition rep = p->repetition();
  double first_copy = 0.0;  // the fastest sample of the first copy on the 1 ms grid
  for (double t = 0.0; t <= rep.start_s + rep.period_s; t += 1e-3) {
    first_copy = std::max(first_copy, std::abs(p->nominal(std::round(t / 1e-3) * 1e-3).vel[1]));
  }
  double all_copies = 0.0;
  for (long i = 0; static_cast<double>(i) * 1e-3 <= p->duration_s(); ++i) {
    all_copies = std::max(all_copies, std::abs(p->nominal(static_cast<double>(i) * 1e-3).vel[1]));
  }
  ASSERT_GT(all_copies, first_copy * (1.0 + 1e-9)) << "the copies are sampled at the same phases: pick another speed";
  limits.joint[1].max_velocity_rad_s = 0.5 * (first_copy + all_copies);
  const Both b = validate_both(*p, limits);
  ASSERT_TRUE(b.exhaustive.has_value());
  ASSERT_TRUE(b.bounded.has_value()) << "missed a speed the exhaustive walk sees in a later repetition";
  expect_same_verdict(b, "peak between samples");
  EXPECT_GT(b.bounded_work.refined_samples, 0u);
  EXPECT_LT(reported_time(*b.bounded), rep.start_s + rep.period_s);  // in the first repetition
}

// The cost: points evaluated, not time. A 0.1 deg/s CPM of 1000 repetitions (a 2-minute
// cycle) costs what 3 repetitions cost, and the --duration cut costs less still.
TEST(BoundedValidation, WorkDoesNotGrowWithRepetitions) {
  const Posture posture = Posture::supine();
  const ExerciseLimits limits = default_exercise_limits(posture);
  Exercise ex = load_exercise("cpm-knee");
  ex.cpm.to_rad = 6 * kDeg;
  ex.cpm.speed_rad_s = 0.1 * kDeg;  // 60 s a sweep
  ex.cpm.hold_s = 0.0;
  const Vec3 start = posture.to_model_rad(Vec3::Zero());
  auto work = [&](int reps, double until_s) {
    ex.cpm.repetitions = reps;
    const auto p = build(ex, posture, limits, start);
    ValidationWork w;
    EXPECT_EQ(validate(*p, limits, {until_s, false, &w}), std::nullopt);
    return w;
  };
  const ValidationWork w3 = work(3, kInf), w10 = work(10, kInf), w1000 = work(1000, kInf);
  EXPECT_EQ(w1000.plan_samples, w10.plan_samples);
  EXPECT_EQ(w1000.stops, w10.stops);
  EXPECT_EQ(w1000.stop_samples, w10.stop_samples);
  EXPECT_LE(w1000.plan_samples, w3.plan_samples);
  // Two 120 s cycles plus the 0.02 s margins at 1 ms, and the stops every 5 ms of the same.
  EXPECT_LE(w1000.plan_samples, 240'000u + 60u);
  EXPECT_LE(w1000.stops, 48'000u + 20u);
  EXPECT_GE(w1000.plan_samples, 240'000u);
  // --duration 30 s: the first 30 s and the stop from there.
  const ValidationWork cut = work(1000, 30.0);
  EXPECT_LE(cut.plan_samples, 30'000u + 5u);
  EXPECT_GE(cut.plan_samples, 30'000u);
  // The exhaustive walk grows with the repetitions (10 x 120 s at 1 ms).
  ex.cpm.repetitions = 10;
  const auto p10 = build(ex, posture, limits, start);
  ValidationWork all;
  EXPECT_EQ(validate(*p10, limits, {kInf, true, &all}), std::nullopt);
  EXPECT_EQ(all.plan_samples, static_cast<std::uint64_t>(std::ceil(p10->duration_s() / 1e-3)) + 1);
}

TEST(BoundedValidation, DriveFeasibilityWalksTheSameStretches) {
  const Posture posture = Posture::standing();
  const ExerciseLimits limits = default_exercise_limits(posture);
  DriveFeasibilityLimits drives;
  drives.current_max_A = {20.0, 20.0, 20.0};
  Exercise ex = load_exercise("gait");
  const Vec3 start = posture.to_model_rad(Vec3::Zero());
  auto samples = [&](int cycles, bool exhaustive, double until_s = kInf) {
    ex.gait.cycles = cycles;
    const auto p = build(ex, posture, limits, start);
    std::uint64_t n = 0;
    const auto bounded = check_drive_feasibility(*p, llrr::sim::RobotParams{}, drives, "standing",
                                                 {until_s, exhaustive, &n});
    const auto all = check_drive_feasibility(*p, llrr::sim::RobotParams{}, drives, "standing",
                                             {until_s, !exhaustive, nullptr});
    EXPECT_EQ(bounded.has_value(), all.has_value());
    if (bounded && all) {
      EXPECT_EQ(without_numbers(*bounded), without_numbers(*all));
    }
    return n;
  };
  // Equal but for where the last window's first grid point falls.
  EXPECT_NEAR(static_cast<double>(samples(10, false)), static_cast<double>(samples(1000, false)), 2.0);
  EXPECT_LT(samples(10, false), samples(10, true));
  EXPECT_LT(samples(1000, false, 5.0), 5'010u);
  // A supply just short of the plan's peak voltage demand, wherever it lies.
  ex.gait.cycles = 6;
  const auto p = build(ex, posture, limits, start);
  const auto demand = drive_demand(*p, llrr::sim::RobotParams{}, false, 0.001, 0.005, true);
  drives.supply_V = 0.999 * demand[1].voltage_V.value / drives.voltage_margin;
  const auto bounded = check_drive_feasibility(*p, llrr::sim::RobotParams{}, drives, "standing");
  const auto all = check_drive_feasibility(*p, llrr::sim::RobotParams{}, drives, "standing", {kInf, true, nullptr});
  ASSERT_TRUE(all.has_value());
  ASSERT_TRUE(bounded.has_value());
  EXPECT_EQ(without_numbers(*bounded), without_numbers(*all));
}

}  // namespace
}  // namespace llrr::firmware
