// Compiled exercises: cpm-knee timing and amplitude, soft start from an offset pose, soft stop
// from mid-motion, the gait cycle.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "firmware/exercise/exercise.h"
#include "firmware/exercise/exercise_player.h"

namespace llrr::firmware {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Walks a reference source with a fixed step and checks that position, velocity and
// acceleration are mutually consistent (no jumps): the trapezoidal integral of the velocity
// over one step matches the position change.
struct Walk {
  double max_speed = 0.0;
  double max_pos_step_error = 0.0;
  double max_vel_step_error = 0.0;
};
Walk walk(ReferenceSource& src, double t0, double t1, std::size_t joint, double dt = 1e-3) {
  Walk w;
  Reference prev = src.sample(t0);
  for (double t = t0 + dt; t <= t1 + 1e-12; t += dt) {
    const Reference r = src.sample(t);
    w.max_speed = std::max(w.max_speed, std::abs(r.qd_rad_s[joint]));
    const double dq = r.q_rad[joint] - prev.q_rad[joint];
    w.max_pos_step_error =
        std::max(w.max_pos_step_error, std::abs(dq - 0.5 * dt * (r.qd_rad_s[joint] + prev.qd_rad_s[joint])));
    const double dv = r.qd_rad_s[joint] - prev.qd_rad_s[joint];
    w.max_vel_step_error =
        std::max(w.max_vel_step_error, std::abs(dv - 0.5 * dt * (r.qdd_rad_s2[joint] + prev.qdd_rad_s2[joint])));
    prev = r;
  }
  return w;
}

const Posture kSupine = Posture::supine();

TEST(CpmKnee, ReachesExactly60DegInTheExpectedTime) {
  const Exercise ex = load_exercise("cpm-knee");
  const ExerciseLimits limits = default_exercise_limits(kSupine);
  const Vec3 neutral = kSupine.to_model_rad(Vec3::Zero());
  auto p = compile_exercise(ex, kSupine, limits, neutral);
  // Already at the first point: no soft start. 60 deg at a mean 30 deg/s = 2 s a sweep,
  // 0.5 s hold at each end: 2 + 0.5 + 2 + 0.5.
  EXPECT_EQ(p->soft_start_duration_s(), 0.0);
  EXPECT_NEAR(p->duration_s(), 5.0, 1e-12);
  EXPECT_NEAR(p->sample(2.0).q_rad[1], -60.0 * kDeg, 1e-12);  // q2 = -knee flexion
  EXPECT_NEAR(p->sample(2.25).q_rad[1], -60.0 * kDeg, 1e-12);
  double min_q2 = 0.0;
  for (double t = 0.0; t <= 5.0; t += 1e-3) min_q2 = std::min(min_q2, p->sample(t).q_rad[1]);
  EXPECT_NEAR(min_q2, -60.0 * kDeg, 1e-9);  // never beyond 60 deg
  // Peak speed is the min-jerk 1.875 x the mean, at mid-sweep; hip and ankle do not move.
  EXPECT_NEAR(p->sample(1.0).qd_rad_s[1], -1.875 * 30.0 * kDeg, 1e-12);
  EXPECT_NEAR(p->sample(3.5).qd_rad_s[1], 1.875 * 30.0 * kDeg, 1e-12);
  const Walk w = walk(*p, 0.0, 5.0, 1);
  EXPECT_NEAR(w.max_speed, 1.875 * 30.0 * kDeg, 1e-6);
  for (double t = 0.0; t <= 6.0; t += 0.1) {
    EXPECT_EQ(p->sample(t).q_rad[0], neutral[0]);
    EXPECT_EQ(p->sample(t).q_rad[2], neutral[2]);
  }
  EXPECT_NEAR(p->sample(5.0).q_rad[1], 0.0, 1e-12);
  EXPECT_FALSE(p->finished(4.99));
  EXPECT_TRUE(p->finished(5.0));
  EXPECT_EQ(p->name(), "cpm-knee");
}

TEST(CpmKnee, SoftStartFromAnOffsetPoseIsSmoothAndGentle) {
  const Exercise ex = load_exercise("cpm-knee");
  const ExerciseLimits limits = default_exercise_limits(kSupine);
  const Vec3 start = kSupine.to_model_rad(Vec3(5.0 * kDeg, 20.0 * kDeg, -5.0 * kDeg));
  auto p = compile_exercise(ex, kSupine, limits, start);
  // Knee 20 -> 0 deg at the soft-start mean speed of 10 deg/s: 2 s. Hip and ankle keep their
  // measured pose (cpm-knee gives no hold pose).
  EXPECT_NEAR(p->soft_start_duration_s(), 2.0, 1e-12);
  EXPECT_NEAR(p->duration_s(), 7.0, 1e-12);
  const Reference r0 = p->sample(0.0);
  EXPECT_TRUE(r0.q_rad.isApprox(start));
  EXPECT_EQ(r0.qd_rad_s.norm(), 0.0);
  EXPECT_EQ(r0.qdd_rad_s2.norm(), 0.0);
  EXPECT_NEAR(p->sample(2.0).q_rad[1], 0.0, 1e-12);
  EXPECT_NEAR(p->sample(4.0).q_rad[1], -60.0 * kDeg, 1e-12);
  EXPECT_NEAR(p->sample(3.0).q_rad[0], start[0], 1e-15);
  const Walk ws = walk(*p, 0.0, 2.0, 1);
  EXPECT_LE(ws.max_speed, 1.875 * 10.0 * kDeg + 1e-9);
  EXPECT_GE(ws.max_speed, 1.875 * 10.0 * kDeg - 1e-6);
  const Walk w = walk(*p, 0.0, 7.0, 1);  // across the start -> exercise seam as well
  EXPECT_LT(w.max_pos_step_error, 1e-7);
  EXPECT_LT(w.max_vel_step_error, 1e-5);
  EXPECT_NEAR(p->sample(1.999999).qd_rad_s[1], p->sample(2.000001).qd_rad_s[1], 1e-6);
}

TEST(CpmKnee, SoftStopFromMidMotionDeceleratesToRestWithinBound) {
  const Exercise ex = load_exercise("cpm-knee");
  const ExerciseLimits limits = default_exercise_limits(kSupine);
  auto p = compile_exercise(ex, kSupine, limits, kSupine.to_model_rad(Vec3::Zero()));
  const double t_stop = 1.0;  // mid-sweep, peak speed
  const Reference before = p->sample(t_stop);
  p->request_stop(t_stop);
  EXPECT_TRUE(p->stop_requested());
  const Reference at = p->sample(t_stop);
  EXPECT_TRUE(at.q_rad.isApprox(before.q_rad));
  EXPECT_TRUE(at.qd_rad_s.isApprox(before.qd_rad_s));
  EXPECT_NEAR((at.qdd_rad_s2 - before.qdd_rad_s2).norm(), 0.0, 1e-12);
  const double bound = SoftStop::max_duration_s(limits.joint[1].max_velocity_rad_s, limits.stop);
  const double t_end = p->stop_end_s();
  EXPECT_LE(t_end - t_stop, bound);
  EXPECT_FALSE(p->finished(t_end - 1e-3));
  EXPECT_TRUE(p->finished(t_end));
  const Walk w = walk(*p, t_stop, t_end + 0.5, 1);
  EXPECT_LT(w.max_pos_step_error, 1e-7);
  EXPECT_LT(w.max_vel_step_error, 1e-5);
  EXPECT_LE(w.max_speed, std::abs(before.qd_rad_s[1]) + 1e-12);  // braking only
  // Within the limits all along, at rest afterwards, and the motion went no further than the
  // braking distance of the quartic stop (v T / 2 + a T^2 / 12).
  for (double t = t_stop; t <= t_end + 1.0; t += 1e-3) {
    const Reference r = p->sample(t);
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_GE(r.q_rad[j], limits.joint[j].min_rad);
      EXPECT_LE(r.q_rad[j], limits.joint[j].max_rad);
    }
  }
  const Reference rest = p->sample(t_end + 1.0);
  EXPECT_EQ(rest.qd_rad_s.norm(), 0.0);
  const double T = t_end - t_stop;
  EXPECT_NEAR(rest.q_rad[1],
              before.q_rad[1] + before.qd_rad_s[1] * T / 2 + before.qdd_rad_s2[1] * T * T / 12, 1e-12);
  // A second request does not restart the braking.
  p->request_stop(t_stop + 0.1);
  EXPECT_DOUBLE_EQ(p->stop_end_s(), t_end);
}

TEST(CpmKnee, ProtectiveStopBrakesFromTheMeasuredStateNotTheReference) {
  const Exercise ex = load_exercise("cpm-knee");
  const ExerciseLimits limits = default_exercise_limits(kSupine);
  auto p = compile_exercise(ex, kSupine, limits, kSupine.to_model_rad(Vec3::Zero()));
  const double t_stop = 1.0;
  const Reference ref = p->sample(t_stop);
  // The patient holds the knee 10 deg behind the reference, moving slowly the other way.
  const Vec3 q_meas = ref.q_rad + Vec3(0.0, 10 * kDeg, 0.0);
  const Vec3 qd_meas(0.0, 0.05, 0.0);
  p->request_stop_from(t_stop, q_meas, qd_meas);
  const Reference at = p->sample(t_stop);
  EXPECT_TRUE(at.q_rad.isApprox(q_meas, 1e-12));
  EXPECT_TRUE(at.qd_rad_s.isApprox(qd_meas, 1e-12));
  const double t_end = p->stop_end_s();
  const Reference rest = p->sample(t_end + 0.5);
  EXPECT_EQ(rest.qd_rad_s.norm(), 0.0);
  // Braking from 0.05 rad/s travels v T / 2 in the direction the limb moved, never towards
  // the exercise's reference (which lies in the opposite direction).
  const double T = t_end - t_stop;
  EXPECT_NEAR(rest.q_rad[1], q_meas[1] + qd_meas[1] * T / 2, 1e-12);
  for (double t = t_stop; t <= t_end; t += 1e-3) EXPECT_GE(p->sample(t).q_rad[1], q_meas[1] - 1e-12);
  // The first request wins here too.
  p->request_stop(t_stop + 0.1);
  EXPECT_DOUBLE_EQ(p->stop_end_s(), t_end);
}

TEST(CpmKnee, StopDuringTheSoftStart) {
  const Exercise ex = load_exercise("cpm-knee");
  const ExerciseLimits limits = default_exercise_limits(kSupine);
  auto p = compile_exercise(ex, kSupine, limits, kSupine.to_model_rad(Vec3(0, 30 * kDeg, 0)));
  p->request_stop(1.5);
  EXPECT_TRUE(p->finished(p->stop_end_s()));
  EXPECT_EQ(p->sample(p->stop_end_s() + 1.0).qd_rad_s.norm(), 0.0);
  EXPECT_LT(p->stop_end_s(), p->soft_start_duration_s());  // the exercise itself never starts
}

TEST(Cpm, RepetitionsAndHoldPose) {
  const Exercise ex = load_exercise("cpm-hip");
  const ExerciseLimits limits = default_exercise_limits(kSupine);
  auto p = compile_exercise(ex, kSupine, limits, kSupine.to_model_rad(Vec3::Zero()));
  // Knee moves to its 10 deg hold pose first (soft start), hip cycles 0-30 deg three times:
  // each cycle = 2 sweeps of 3 s + 2 holds of 1 s.
  const double ts = p->soft_start_duration_s();
  EXPECT_NEAR(ts, 1.0, 1e-12);  // 10 deg at 10 deg/s
  EXPECT_NEAR(p->duration_s(), ts + 3 * 8.0, 1e-12);
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(p->sample(ts + 8.0 * k + 3.5).q_rad[0], 30 * kDeg, 1e-12);
    EXPECT_NEAR(p->sample(ts + 8.0 * k + 7.5).q_rad[0], 0.0, 1e-12);
  }
  EXPECT_NEAR(p->sample(ts + 5.0).q_rad[1], -10 * kDeg, 1e-12);
}

TEST(Gait, FitsStartsGentlyAndRepeatsEveryPeriod) {
  const Exercise ex = load_exercise("gait");
  ASSERT_EQ(ex.type, ExerciseType::kGait);
  const ExerciseLimits limits = default_exercise_limits(kSupine);
  const Vec3 start = kSupine.to_model_rad(Vec3(3 * kDeg, 5 * kDeg, 0));
  auto p = compile_exercise(ex, kSupine, limits, start);
  const double ts = p->soft_start_duration_s();
  const double P = ex.gait.period_s;
  EXPECT_DOUBLE_EQ(P, 2.0);  // 0.5 Hz
  EXPECT_NEAR(p->duration_s(), ts + P * (ex.gait.cycles + 2), 1e-12);
  // Soft start ends at the anatomical neutral pose, where the fade-in begins at rest.
  const Reference r = p->sample(ts);
  EXPECT_TRUE(r.q_rad.isApprox(kSupine.to_model_rad(Vec3::Zero())));
  EXPECT_LT(r.qd_rad_s.norm(), 1e-12);
  // Full cycles repeat with the period.
  for (double t = ts + P; t < ts + 3 * P; t += 0.01) {
    EXPECT_NEAR(p->sample(t).q_rad[1], p->sample(t + P).q_rad[1], 1e-9);
    EXPECT_NEAR(p->sample(t).qd_rad_s[2], p->sample(t + 5 * P).qd_rad_s[2], 1e-8);
  }
  // Knee reaches the file's 58 deg peak region, stays within flexion [0, 62] deg.
  double max_flex = -1.0, min_flex = 1.0;
  for (double t = ts + P; t < ts + 2 * P; t += 1e-3) {
    const double flex = -p->sample(t).q_rad[1];
    max_flex = std::max(max_flex, flex);
    min_flex = std::min(min_flex, flex);
  }
  EXPECT_GT(max_flex, 57.0 * kDeg);
  EXPECT_LT(max_flex, 62.0 * kDeg);
  EXPECT_GT(min_flex, 0.0);
  for (std::size_t j = 0; j < 3; ++j) {
    const Walk w = walk(*p, 0.0, p->duration_s() + 1.0, j);
    EXPECT_LT(w.max_pos_step_error, 1e-6) << j;
    EXPECT_LT(w.max_vel_step_error, 1e-4) << j;
    EXPECT_LE(w.max_speed, limits.joint[j].max_velocity_rad_s) << j;
  }
  EXPECT_TRUE(p->finished(p->duration_s()));
  EXPECT_TRUE(p->sample(p->duration_s() + 3.0).q_rad.isApprox(kSupine.to_model_rad(Vec3::Zero())));
}

TEST(Gait, SoftStopMidSwingStaysWithinLimits) {
  const Exercise ex = load_exercise("gait");
  const ExerciseLimits limits = default_exercise_limits(kSupine);
  auto p = compile_exercise(ex, kSupine, limits, kSupine.to_model_rad(Vec3::Zero()));
  // Fastest knee flexion of a full cycle, then stop there.
  double t_fast = 0.0, v_fast = 0.0;
  for (double t = 2.0; t < 4.0; t += 1e-3) {
    const double v = std::abs(p->sample(t).qd_rad_s[1]);
    if (v > v_fast) {
      v_fast = v;
      t_fast = t;
    }
  }
  p->request_stop(t_fast);
  const double bound = SoftStop::max_duration_s(limits.joint[1].max_velocity_rad_s, limits.stop);
  EXPECT_LE(p->stop_end_s() - t_fast, bound);
  for (double t = t_fast; t < p->stop_end_s() + 0.5; t += 1e-3) {
    const Reference r = p->sample(t);
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_GE(r.q_rad[j], limits.joint[j].min_rad) << j << " " << t;
      EXPECT_LE(r.q_rad[j], limits.joint[j].max_rad) << j << " " << t;
      EXPECT_LE(std::abs(r.qd_rad_s[j]), limits.joint[j].max_velocity_rad_s) << j << " " << t;
    }
  }
  EXPECT_EQ(p->sample(p->stop_end_s() + 0.1).qd_rad_s.norm(), 0.0);
}

}  // namespace
}  // namespace llrr::firmware
