// Quintic / minimum-jerk segments, segment plans, periodic splines, soft stops, gait pattern.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <vector>

#include "firmware/trajectory/gait_pattern.h"
#include "firmware/trajectory/periodic_spline.h"
#include "firmware/trajectory/quintic.h"
#include "firmware/trajectory/segment_plan.h"
#include "firmware/trajectory/soft_stop.h"

namespace llrr::firmware {
namespace {

// The polynomial itself, from its coefficients (eval() returns the stored end state at T).
Sample1 poly(const Quintic& q, double t) {
  const auto& c = q.coefficients();
  Sample1 s;
  for (int i = 5; i >= 0; --i) s.pos = s.pos * t + c[static_cast<std::size_t>(i)];
  for (int i = 5; i >= 1; --i) s.vel = s.vel * t + i * c[static_cast<std::size_t>(i)];
  for (int i = 5; i >= 2; --i) s.acc = s.acc * t + i * (i - 1) * c[static_cast<std::size_t>(i)];
  return s;
}

TEST(Quintic, MinJerkBoundaryConditionsAndAnalyticPeaks) {
  const double from = -0.3, to = 1.2, T = 2.5;
  const Quintic q = Quintic::min_jerk(from, to, T);
  const Sample1 s = poly(q, 0.0), e = poly(q, T);
  EXPECT_DOUBLE_EQ(s.pos, from);
  EXPECT_DOUBLE_EQ(s.vel, 0.0);
  EXPECT_DOUBLE_EQ(s.acc, 0.0);
  EXPECT_NEAR(e.pos, to, 1e-12);
  EXPECT_NEAR(e.vel, 0.0, 1e-12);
  EXPECT_NEAR(e.acc, 0.0, 1e-12);
  // Textbook closed form x(s) = from + delta (10 s^3 - 15 s^4 + 6 s^5).
  const double delta = to - from;
  for (double t = 0.0; t <= T; t += 0.01) {
    const double u = t / T;
    EXPECT_NEAR(poly(q, t).pos, from + delta * (10 * std::pow(u, 3) - 15 * std::pow(u, 4) + 6 * std::pow(u, 5)), 1e-12);
  }
  double vmax = 0.0, amax = 0.0;
  for (double t = 0.0; t <= T; t += 1e-4) {
    vmax = std::max(vmax, std::abs(q.eval(t).vel));
    amax = std::max(amax, std::abs(q.eval(t).acc));
  }
  EXPECT_NEAR(q.eval(T / 2).vel, 1.875 * delta / T, 1e-12);
  EXPECT_NEAR(vmax, 1.875 * delta / T, 1e-9);
  EXPECT_NEAR(amax, 10.0 / std::sqrt(3.0) * delta / (T * T), 1e-6);
  EXPECT_NEAR(kMinJerkPeakAccelFactor, 10.0 / std::sqrt(3.0), 1e-15);
  // Clamped outside [0, T].
  EXPECT_DOUBLE_EQ(q.eval(-1.0).pos, from);
  EXPECT_NEAR(q.eval(T + 1.0).pos, to, 1e-12);
}

TEST(Quintic, GeneralBoundaryConditionsAreExact) {
  const Sample1 s{0.4, -1.3, 7.0}, e{-0.2, 0.6, -2.5};
  const double T = 0.8;
  const Quintic q = Quintic::from_boundary(s, e, T);
  EXPECT_NEAR(poly(q, 0).pos, s.pos, 1e-12);
  EXPECT_NEAR(poly(q, 0).vel, s.vel, 1e-12);
  EXPECT_NEAR(poly(q, 0).acc, s.acc, 1e-12);
  EXPECT_NEAR(poly(q, T).pos, e.pos, 1e-12);
  EXPECT_NEAR(poly(q, T).vel, e.vel, 1e-11);
  EXPECT_NEAR(poly(q, T).acc, e.acc, 1e-10);
  EXPECT_NEAR(q.eval(T - 1e-9).vel, e.vel, 1e-7);  // eval() agrees with the polynomial up to T
  // The analytic derivatives agree with central differences.
  const double h = 1e-5;
  for (double t = 0.05; t < T - 0.05; t += 0.05) {
    EXPECT_NEAR(q.eval(t).vel, (q.eval(t + h).pos - q.eval(t - h).pos) / (2 * h), 1e-6);
    EXPECT_NEAR(q.eval(t).acc, (q.eval(t + h).vel - q.eval(t - h).vel) / (2 * h), 1e-5);
  }
}

TEST(Quintic, DurationsForMeanAndPeakSpeed) {
  EXPECT_DOUBLE_EQ(min_jerk_duration_for_mean_speed(-0.6, 0.3), 2.0);
  const double T = min_jerk_duration_for_peak_speed(1.0, 0.5);
  double vmax = 0.0;
  const Quintic q = Quintic::min_jerk(0.0, 1.0, T);
  for (double t = 0.0; t <= T; t += 1e-4) vmax = std::max(vmax, q.eval(t).vel);
  EXPECT_NEAR(vmax, 0.5, 1e-9);
}

TEST(Quintic, BlendIsMinJerkShapeWithDerivatives) {
  const double h = 1e-6;
  for (double u = 0.01; u < 1.0; u += 0.01) {
    EXPECT_NEAR(min_jerk_blend(u).vel, (min_jerk_blend(u + h).pos - min_jerk_blend(u - h).pos) / (2 * h), 1e-7);
    EXPECT_NEAR(min_jerk_blend(u).acc, (min_jerk_blend(u + h).vel - min_jerk_blend(u - h).vel) / (2 * h), 1e-6);
    EXPECT_NEAR(min_jerk_blend(u).pos, Quintic::min_jerk(0.0, 1.0, 1.0).eval(u).pos, 1e-12);
  }
  EXPECT_EQ(min_jerk_blend(-1.0).pos, 0.0);
  EXPECT_EQ(min_jerk_blend(2.0).pos, 1.0);
}

TEST(SegmentPlan, MovesHoldsAndRepetitions) {
  SegmentPlan p(Vec3(0.0, 0.0, 0.0));
  ASSERT_TRUE(p.append_move(Vec3(1.0, -1.0, 0.5), 2.0));
  ASSERT_TRUE(p.append_hold(0.5));
  ASSERT_TRUE(p.append_move(Vec3(0.0, 0.0, 0.0), 2.0));
  EXPECT_FALSE(p.append_hold(0.0));
  p.set_repetitions(3);
  EXPECT_TRUE(p.closes_cycle());
  EXPECT_DOUBLE_EQ(p.cycle_duration_s(), 4.5);
  EXPECT_DOUBLE_EQ(p.duration_s(), 13.5);
  EXPECT_NEAR(p.sample(2.0).pos[0], 1.0, 1e-12);
  EXPECT_NEAR(p.sample(2.3).pos[1], -1.0, 1e-12);
  EXPECT_NEAR(p.sample(1.0).vel[0], 1.875 / 2.0, 1e-12);
  for (double t = 0.0; t < 4.5; t += 0.037) {  // every repetition is the same
    EXPECT_NEAR(p.sample(t).pos[2], p.sample(t + 9.0).pos[2], 1e-12);
  }
  EXPECT_NEAR(p.sample(100.0).pos.norm(), 0.0, 1e-12);
  EXPECT_EQ(p.sample(100.0).vel.norm(), 0.0);
}

TEST(SegmentPlan, CapacityIsEnforced) {
  SegmentPlan p(Vec3::Zero());
  for (std::size_t i = 0; i < SegmentPlan::kCapacity; ++i) ASSERT_TRUE(p.append_hold(0.1));
  EXPECT_FALSE(p.append_hold(0.1));
  EXPECT_FALSE(p.append_move(Vec3::Ones(), 1.0));
  EXPECT_EQ(p.size(), SegmentPlan::kCapacity);
  EXPECT_EQ(p.end_pos(), Vec3::Zero());
}

PeriodicSpline test_spline() {
  const std::vector<double> x{0.0, 0.12, 0.3, 0.55, 0.7, 0.9};
  const std::vector<double> y{0.1, 0.5, -0.2, 0.0, 1.0, 0.4};
  return PeriodicSpline(x, y);
}

TEST(PeriodicSpline, InterpolatesKeyframesAndIsPeriodic) {
  const PeriodicSpline s = test_spline();
  const std::vector<double> x{0.0, 0.12, 0.3, 0.55, 0.7, 0.9};
  const std::vector<double> y{0.1, 0.5, -0.2, 0.0, 1.0, 0.4};
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_NEAR(s.eval(x[i]).pos, y[i], 1e-12);
  for (double u = -2.0; u < 3.0; u += 0.0173) {
    const Sample1 a = s.eval(u), b = s.eval(u + 1.0);
    EXPECT_NEAR(a.pos, b.pos, 1e-9);
    EXPECT_NEAR(a.vel, b.vel, 1e-8);
    EXPECT_NEAR(a.acc, b.acc, 1e-7);
  }
}

TEST(PeriodicSpline, IsC2EverywhereIncludingTheWrap) {
  const PeriodicSpline s = test_spline();
  // Derivatives against finite differences, and no jump in pos/vel/acc across any knot or the
  // wrap from 1 to 0 (the second derivative is what a plain cubic loses at the seam).
  const double h = 1e-6;
  for (double u = -0.5; u < 1.5; u += 0.01) {
    EXPECT_NEAR(s.eval(u).vel, (s.eval(u + h).pos - s.eval(u - h).pos) / (2 * h), 1e-5) << u;
    EXPECT_NEAR(s.eval(u).acc, (s.eval(u + h).vel - s.eval(u - h).vel) / (2 * h), 1e-3) << u;
  }
  const std::vector<double> knots{0.0, 0.12, 0.3, 0.55, 0.7, 0.9, 1.0};
  const double e = 1e-9;
  for (double k : knots) {
    EXPECT_NEAR(s.eval(k - e).pos, s.eval(k + e).pos, 1e-7) << k;
    EXPECT_NEAR(s.eval(k - e).vel, s.eval(k + e).vel, 1e-6) << k;
    EXPECT_NEAR(s.eval(k - e).acc, s.eval(k + e).acc, 1e-4) << k;
  }
}

TEST(PeriodicSpline, ReproducesASineWellWithFewKnots) {
  // An independent check of the solve: a periodic spline through 16 samples of a sine.
  std::vector<double> x, y;
  for (int i = 0; i < 16; ++i) {
    x.push_back(i / 16.0);
    y.push_back(std::sin(2 * std::numbers::pi * i / 16.0));
  }
  const PeriodicSpline s(x, y);
  for (double u = 0.0; u < 1.0; u += 0.01) {
    EXPECT_NEAR(s.eval(u).pos, std::sin(2 * std::numbers::pi * u), 2e-4);
    EXPECT_NEAR(s.eval(u).vel, 2 * std::numbers::pi * std::cos(2 * std::numbers::pi * u), 1e-2);
  }
}

TEST(PeriodicSpline, RejectsBadKeyframes) {
  const std::vector<double> two{0.0, 0.5};
  EXPECT_THROW(PeriodicSpline(two, two), std::invalid_argument);
  const std::vector<double> unsorted{0.0, 0.5, 0.4}, v{0, 1, 2};
  EXPECT_THROW(PeriodicSpline(unsorted, v), std::invalid_argument);
  const std::vector<double> beyond{0.0, 0.5, 1.0};
  EXPECT_THROW(PeriodicSpline(beyond, v), std::invalid_argument);
}

TEST(SoftStop, ReachesRestContinuouslyFromAMovingState) {
  Sample3 at;
  at.pos = Vec3(0.2, -0.5, 1.5);
  at.vel = Vec3(1.0, -2.0, 0.3);
  at.acc = Vec3(3.0, 4.0, -1.0);
  const SoftStopSettings settings{10.0, 0.25};
  const SoftStop stop = SoftStop::from_state(at, settings);
  EXPECT_DOUBLE_EQ(stop.duration_s(), 1.5 * 2.0 / 10.0);
  const Sample3 s = stop.eval(0.0), e = stop.eval(stop.duration_s());
  EXPECT_TRUE(s.pos.isApprox(at.pos));
  EXPECT_TRUE(s.vel.isApprox(at.vel));
  EXPECT_TRUE(s.acc.isApprox(at.acc));
  EXPECT_LT(e.vel.norm(), 1e-12);
  EXPECT_LT(e.acc.norm(), 1e-9);
  const double T = stop.duration_s();
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(e.pos[j], at.pos[j] + at.vel[j] * T / 2 + at.acc[j] * T * T / 12, 1e-12);
  }
  EXPECT_LE(T, SoftStop::max_duration_s(2.0, settings));
  EXPECT_DOUBLE_EQ(SoftStop::from_state(Sample3{}, settings).duration_s(), 0.25);
}

TEST(SoftStop, FreeEndPositionMakesItMinimumJerk) {
  // With the end position free the optimum is a quartic: perturbing the end position of the
  // quintic through the same boundary states can only increase the integral of jerk^2.
  Sample3 at;
  at.vel = Vec3(1.5, 0.0, 0.0);
  at.acc = Vec3(-2.0, 0.0, 0.0);
  const SoftStop stop = SoftStop::from_state(at, {10.0, 0.3});
  const double T = stop.duration_s();
  auto cost = [&](double end_pos) {
    const Quintic q = Quintic::from_boundary({0.0, 1.5, -2.0}, {end_pos, 0.0, 0.0}, T);
    const auto& c = q.coefficients();
    double sum = 0.0;
    const int n = 2000;
    for (int i = 0; i < n; ++i) {
      const double t = (i + 0.5) * T / n;
      const double jerk = 6 * c[3] + 24 * c[4] * t + 60 * c[5] * t * t;
      sum += jerk * jerk * T / n;
    }
    return sum;
  };
  const double best = stop.end_pos()[0];
  EXPECT_LT(cost(best), cost(best + 0.01));
  EXPECT_LT(cost(best), cost(best - 0.01));
}

TEST(GaitPattern, FadesInAndOutAndRepeatsInBetween) {
  std::array<PeriodicSpline, 3> c{test_spline(), test_spline(), test_spline()};
  const double P = 2.0;
  const GaitPattern g(c, P, 3, 0.5);
  EXPECT_DOUBLE_EQ(g.duration_s(), 10.0);
  const Sample3 s = g.eval(0.0), e = g.eval(10.0);
  EXPECT_EQ(s.pos.norm() + s.vel.norm() + s.acc.norm(), 0.0);
  EXPECT_LT(e.pos.norm() + e.vel.norm() + e.acc.norm(), 1e-12);
  for (double t = P; t < 3 * P; t += 0.013) {  // full cycles: scaled curve, periodic
    EXPECT_NEAR(g.eval(t).pos[0], 0.5 * c[0].eval(t / P).pos, 1e-12);
    EXPECT_NEAR(g.eval(t).vel[1], g.eval(t + P).vel[1], 1e-9);
  }
  // Time derivatives are consistent with the positions across the whole timeline (C2).
  const double h = 1e-6;
  for (double t = 0.001; t < 10.0; t += 0.01) {
    EXPECT_NEAR(g.eval(t).vel[2], (g.eval(t + h).pos[2] - g.eval(t - h).pos[2]) / (2 * h), 1e-5) << t;
    EXPECT_NEAR(g.eval(t).acc[2], (g.eval(t + h).vel[2] - g.eval(t - h).vel[2]) / (2 * h), 1e-3) << t;
  }
  for (double t : {P, 4.0 * P}) {  // envelope seams
    EXPECT_NEAR(g.eval(t - 1e-9).acc[0], g.eval(t + 1e-9).acc[0], 1e-5);
  }
}

}  // namespace
}  // namespace llrr::firmware
