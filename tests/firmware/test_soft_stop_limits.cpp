// The limit-aware controlled stop (firmware/trajectory/soft_stop.h, bounds from
// firmware/config/stop_bounds.h) on the sim board's limits and robot (the robot alone: the
// defaults of sim/params/robot_params.h, boards/sim/robot.yaml). Expectations are the quartic's
// closed form (travel v T / 2 + a T^2 / 12, peak deceleration 1.5 v / T), and the torques the
// planned stop needs by the second, generic dynamics formulation (recursive Newton-Euler,
// sim/dynamics/newton_euler.h), not the closed form the bounds were taken from.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "firmware/config/board_config.h"
#include "firmware/config/patient_profile.h"
#include "firmware/config/stop_bounds.h"
#include "firmware/trajectory/soft_stop.h"
#include "sim/dynamics/newton_euler.h"

namespace llrr::firmware {
namespace {

const std::string kBoard = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";
constexpr double kDeg = 3.14159265358979323846 / 180.0;

struct Fixture {
  BoardConfig board = load_board_config(kBoard);
  SoftStopSettings settings{};  // the nominal 20 rad/s^2, 0.25 s
  Fixture() { settings.limits = controlled_stop_limits(board.robot, board.limits, board.controller.caps.torque_max_Nm); }
  // Without the supervisor's prediction envelope, so the fit is the quartic's travel alone.
  SoftStopSettings without_envelope() const {
    SoftStopSettings s = settings;
    for (auto& j : s.limits.joint) j.brake_time_s = 0.0;
    return s;
  }
  double knee_max() const { return board.limits.joints[1].hard_max_rad - kStopLimitMargin_rad; }
};

Sample3 state(const Vec3& q, const Vec3& qd, const Vec3& qdd = Vec3::Zero()) {
  Sample3 s;
  s.pos = q;
  s.vel = qd;
  s.acc = qdd;
  return s;
}

// A pose well inside the sim board's ranges (model deg: hip -60, knee -30, ankle 80).
const Vec3 kMid(-60.0 * kDeg, -30.0 * kDeg, 80.0 * kDeg);

// Largest |acc| of joint j over the stop, sampled every 10 us.
double sampled_peak_acc(const SoftStop& s, std::size_t j) {
  double peak = 0.0;
  for (double t = 0.0; t <= s.duration_s(); t += 1e-5) peak = std::fmax(peak, std::fabs(s.eval(t).acc[j]));
  return peak;
}

TEST(SoftStopLimits, FarFromTheLimitsTheStopIsTheNominalQuartic) {
  const Fixture f;
  const Sample3 at = state(kMid, Vec3(1.0, -2.0, 0.5), Vec3(3.0, 4.0, -1.0));
  const SoftStop s = SoftStop::from_state(at, f.settings);
  const double T = 1.5 * 2.0 / 20.0 < 0.25 ? 0.25 : 1.5 * 2.0 / 20.0;
  EXPECT_DOUBLE_EQ(s.duration_s(), T);
  const Vec3 end = s.end_pos();
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_DOUBLE_EQ(s.joint_duration_s(j), T);
    EXPECT_NEAR(end[j], at.pos[j] + at.vel[j] * T / 2 + at.acc[j] * T * T / 12, 1e-12);
  }
}

// The knee 0.08 rad short of its bound at 1 rad/s: the nominal stop (0.25 s) would travel
// 0.125 rad, past it. The quartic ending exactly at the bound lasts T = 2 d / v = 0.16 s and
// peaks at 1.5 v / T = 9.4 rad/s^2, which the knee's actuator carries: every joint stops in
// 0.16 s, together.
TEST(SoftStopLimits, NearALimitItBrakesHarderAndEndsAtTheBoundTogether) {
  const Fixture f;
  const double d = 0.08, v = 1.0;
  Vec3 q = kMid;
  q[1] = f.knee_max() - d;
  const Sample3 at = state(q, Vec3(0.3, v, -0.2));
  const SoftStop s = SoftStop::from_state(at, f.without_envelope());
  EXPECT_NEAR(s.duration_s(), 2.0 * d / v, 1e-9);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_DOUBLE_EQ(s.joint_duration_s(j), s.duration_s());
  EXPECT_LE(s.end_pos()[1], f.knee_max());
  EXPECT_NEAR(s.end_pos()[1], f.knee_max(), 1e-9);
  // Never past the bound on the way, and the peak where the closed form puts it.
  double q_max = -INFINITY;
  for (double t = 0.0; t <= s.duration_s() + 0.05; t += 1e-5) q_max = std::fmax(q_max, s.eval(t).pos[1]);
  EXPECT_LE(q_max, f.knee_max());
  EXPECT_NEAR(sampled_peak_acc(s, 1), 1.5 * v / s.duration_s(), 1e-3);
  EXPECT_LE(sampled_peak_acc(s, 1), SoftStop::deceleration_bound_rad_s2(f.settings.limits, 1, at.vel));
}

// Continuity where the stop takes over: position, velocity and acceleration of the plan at the
// stop's start, also when a bound shortens it.
TEST(SoftStopLimits, ContinuousInPositionVelocityAndAccelerationAtTheStart) {
  const Fixture f;
  Vec3 q = kMid;
  q[1] = f.knee_max() - 0.06;
  const Sample3 at = state(q, Vec3(0.0, 1.2, 0.7), Vec3(0.0, -5.0, 3.0));
  const SoftStop s = SoftStop::from_state(at, f.settings);
  ASSERT_LT(s.duration_s(), 0.25);  // the bound did shorten it
  const Sample3 e0 = s.eval(0.0);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(e0.pos[j], at.pos[j], 1e-12);
    EXPECT_NEAR(e0.vel[j], at.vel[j], 1e-12);
    EXPECT_NEAR(e0.acc[j], at.acc[j], 1e-9);
  }
  // One 1 ms cycle later the state has moved as its Taylor series says: the remainder is
  // c3 h^3 + c4 h^4 with |c3| <= |v| / T^2 + 2 |a| / (3 T), |c4| <= (|v| + |a| T / 2) / (2 T^3).
  const double h = 1e-3;
  const Sample3 e1 = s.eval(h);
  for (std::size_t j = 0; j < 3; ++j) {
    const double T = s.joint_duration_s(j), v = std::fabs(at.vel[j]), a = std::fabs(at.acc[j]);
    const double rest = (v / (T * T) + 2.0 * a / (3.0 * T)) * h * h * h + (v + a * T / 2) / (2 * T * T * T) * h * h * h * h;
    EXPECT_NEAR(e1.pos[j], at.pos[j] + at.vel[j] * h + 0.5 * at.acc[j] * h * h, rest);
  }
}

// The torques the shortened stop needs, by recursive Newton-Euler with the rotors' reflected
// inertia, stay within each joint's torque (cap and current limit) at every instant of the
// stop, with the stopping joints where the plan puts them and also with the pose anywhere in
// the hard box (the bounds are worst cases over it).
TEST(SoftStopLimits, TheActuatorsCarryTheHarderStopEverywhereInTheRange) {
  const Fixture f;
  Vec3 q = kMid;
  q[1] = f.knee_max() - 0.1;
  const Sample3 at = state(q, Vec3(0.0, 1.4, -0.6));
  const SoftStop s = SoftStop::from_state(at, f.without_envelope());
  ASSERT_LT(s.duration_s(), 0.25);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_DOUBLE_EQ(s.joint_duration_s(j), s.duration_s());
  const sim::RobotParams& robot = f.board.robot;
  std::array<double, 3> torque{};
  for (std::size_t j = 0; j < 3; ++j) {
    const sim::DriveParams& d = robot.drives[j];
    torque[j] = std::fmin(f.board.controller.caps.torque_max_Nm[j],
                          f.board.limits.joints[j].current_max_A * d.gear_ratio * d.torque_constant_Nm_A);
  }
  const Eigen::Vector3d g(robot.gravity_m_s2[0], robot.gravity_m_s2[1], 0.0);
  std::mt19937 rng(7);
  double worst_use = 0.0;
  for (double t = 0.0; t <= s.duration_s(); t += s.duration_s() / 50) {
    const Sample3 p = s.eval(t);
    for (int k = 0; k <= 200; ++k) {
      Vec3 qk = p.pos;
      if (k > 0) {
        for (std::size_t j = 0; j < 3; ++j) {
          const JointSafetyLimits& l = f.board.limits.joints[j];
          qk[j] = std::uniform_real_distribution<double>(l.hard_min_rad, l.hard_max_rad)(rng);
        }
      }
      const Vec3 tau = sim::generic::inverse_dynamics(robot, g, qk, p.vel, p.acc);
      for (std::size_t j = 0; j < 3; ++j) {
        const sim::DriveParams& d = robot.drives[j];
        const double need = tau[j] + d.rotor_inertia_kg_m2 * d.gear_ratio * d.gear_ratio * p.acc[j];
        // Only braking is promised: a joint the stop accelerates or holds at rest is not.
        if (p.vel[j] * p.acc[j] >= 0.0) continue;
        EXPECT_LE(std::fabs(need), torque[j]) << "joint " << j << " t " << t;
        worst_use = std::fmax(worst_use, std::fabs(need) / torque[j]);
      }
    }
  }
  RecordProperty("worst_torque_use", std::to_string(worst_use));
}

// The knee 0.05 rad short of its bound at 3 rad/s: ending there takes T = 2 d / v = 33 ms and
// 1.5 v / T = 135 rad/s^2, beyond what its actuator can promise. It ends AT the bound in that
// time and holds; the ankle, moving far from its limits, stops in the shortest time the
// actuators carry, within its own bound, and the stop lasts no longer than the nominal one.
TEST(SoftStopLimits, BeyondTheActuatorTheStopEndsAtTheBoundAndHolds) {
  const Fixture f;
  const double d = 0.05, v = 3.0;
  Vec3 q = kMid;
  q[1] = f.knee_max() - d;
  const Sample3 at = state(q, Vec3(0.0, v, 1.0));
  const SoftStop s = SoftStop::from_state(at, f.without_envelope());
  const double T_knee = 2.0 * d / v;
  ASSERT_GT(1.5 * v / T_knee, SoftStop::deceleration_bound_rad_s2(f.settings.limits, 1, at.vel));
  EXPECT_NEAR(s.joint_duration_s(1), T_knee, 1e-9);
  EXPECT_GT(s.duration_s(), T_knee);
  EXPECT_LE(s.duration_s(), SoftStop::max_duration_s(v, f.settings));
  double q_max = -INFINITY;
  for (double t = 0.0; t <= s.duration_s() + 0.05; t += 1e-5) q_max = std::fmax(q_max, s.eval(t).pos[1]);
  EXPECT_LE(q_max, f.knee_max());
  EXPECT_NEAR(s.eval(s.duration_s()).pos[1], f.knee_max(), 1e-9);
  EXPECT_EQ(s.eval(s.duration_s() + 1.0).vel[1], 0.0);
  EXPECT_LE(sampled_peak_acc(s, 2), SoftStop::deceleration_bound_rad_s2(f.settings.limits, 2, at.vel));
}

// With the supervisor's prediction horizon (brake_time_s 0.1 s on the sim board) the stop also
// keeps q + qd * 0.1 inside the hard limit less 0.5 deg, so the predicted-crossing check never
// sees one. The
// code checks it at 32 points; between them the envelope's error is at most
// max|e''| (T / 32)^2 / 8, with |e''| <= |acc| + 0.1 |jerk| <= 1.5 v / T + 0.1 x 6 v / T^2.
TEST(SoftStopLimits, ThePredictedCrossingStaysInsideTheBound) {
  const Fixture f;
  const double v = 1.5;
  Vec3 q = kMid;
  q[1] = f.knee_max() - 0.2;
  const SoftStop s = SoftStop::from_state(state(q, Vec3(0.0, v, 0.0)), f.settings);
  const double T = s.duration_s();
  ASSERT_LT(T, 0.25);
  const double tb = f.board.limits.joints[1].brake_time_s;
  const double tol = (1.5 * v / T + tb * 6.0 * v / (T * T)) * (T / 32) * (T / 32) / 8.0;
  double env = -INFINITY;
  for (double t = 0.0; t <= T; t += 1e-5) {
    const Sample3 p = s.eval(t);
    env = std::fmax(env, p.pos[1] + p.vel[1] * tb);
  }
  const double predict_max = f.board.limits.joints[1].hard_max_rad - kStopPredictionSlack_rad;
  EXPECT_LE(env, predict_max + tol);
  EXPECT_GT(env, predict_max - 0.01);  // it is what shortened the stop
  // Without the envelope the same stop would have been longer (it only needs the travel).
  EXPECT_GT(SoftStop::from_state(state(q, Vec3(0.0, v, 0.0)), f.without_envelope()).duration_s(), T);
}

// A joint that begins beyond its bound moving back is not a reason to brake harder; one moving
// further stops in the shortest time the actuators carry.
TEST(SoftStopLimits, BeginningBeyondTheBound) {
  const Fixture f;
  Vec3 q = kMid;
  q[1] = f.knee_max() + 0.005;
  const SoftStop back = SoftStop::from_state(state(q, Vec3(0.0, -1.0, 0.0)), f.settings);
  EXPECT_DOUBLE_EQ(back.duration_s(), 0.25);
  const Sample3 on = state(q, Vec3(0.0, 1.0, 0.0));
  const SoftStop further = SoftStop::from_state(on, f.settings);
  EXPECT_LT(further.duration_s(), 0.25);
  EXPECT_LE(sampled_peak_acc(further, 1), SoftStop::deceleration_bound_rad_s2(f.settings.limits, 1, on.vel) * (1 + 1e-9));
  EXPECT_NEAR(sampled_peak_acc(further, 1), SoftStop::deceleration_bound_rad_s2(f.settings.limits, 1, on.vel), 0.01);
}

// The bounds themselves: ends of the hard range less the margin, and a deceleration bound that
// the closed form of the knee gives with gravity and inertia at their worst in the box (foot
// flexed within [35, 125] deg, so never aligned with the shank).
TEST(SoftStopLimits, TheBoundsComeFromTheRobotDescriptionAndTheLimits) {
  const Fixture f;
  const SoftStopLimits& l = f.settings.limits;
  ASSERT_TRUE(l.active);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_DOUBLE_EQ(l.joint[j].min_rad, f.board.limits.joints[j].hard_min_rad + 1.0 * kDeg);
    EXPECT_DOUBLE_EQ(l.joint[j].max_rad, f.board.limits.joints[j].hard_max_rad - 1.0 * kDeg);
  }
  // Knee at rest: budget / M22 with M22 <= m2 a2^2 + I2 + m3 l2^2 + m3 a3^2 + I3 + 2 m3 a3 l2
  // (+ rotor) and gravity <= g (m2 a2 + m3 l2 + m3 a3): the crude all-aligned worst case is a
  // lower bound of the code's, which takes the box into account, and the code's cannot exceed
  // what the knee does with the crude inertia and no gravity at all.
  const sim::RobotParams& r = f.board.robot;
  const auto& s = r.links[1];
  const auto& ft = r.links[2];
  const double I2 = s.mass_kg * s.length_m * s.length_m / 12, I3 = ft.mass_kg * ft.length_m * ft.length_m / 12;
  const double m22 = s.mass_kg * s.com_m * s.com_m + I2 + ft.mass_kg * s.length_m * s.length_m +
                     ft.mass_kg * ft.com_m * ft.com_m + I3 + 2 * ft.mass_kg * ft.com_m * s.length_m +
                     r.drives[1].rotor_inertia_kg_m2 * 19.0 * 19.0;
  const double g_max = 9.81 * (s.mass_kg * s.com_m + ft.mass_kg * s.length_m + ft.mass_kg * ft.com_m);
  const double torque = 21.6;  // the sim board's knee cap, under 15 A x 19 x 0.08 = 22.8 N m
  const double a = SoftStop::deceleration_bound_rad_s2(l, 1, Vec3(0.0, 1e-9, 0.0));
  EXPECT_GT(a, (torque - g_max * 1.02) / (m22 * 1.02));
  EXPECT_LT(a, torque / (0.5 * m22));
  RecordProperty("knee_deceleration_bound_rad_s2", std::to_string(a));
}

// The figures firmware/safety/README.md quotes: each joint's braking budget and the
// deceleration it promises at rest, for the robot alone and with the reference patient's leg
// (the session's model on the sim board). The patient's leg only adds mass: every bound is
// lower with it.
TEST(SoftStopLimits, FiguresForTheSimBoard) {
  BoardConfig board = load_board_config(kBoard);
  const PatientProfile patient = reference_patient_profile();
  ASSERT_FALSE(apply_patient_limits(patient, board).has_value());
  const SoftStopLimits alone = controlled_stop_limits(board.robot, board.limits, board.controller.caps.torque_max_Nm);
  const SoftStopLimits with_leg =
      controlled_stop_limits(controller_model(board, &patient), board.limits, board.controller.caps.torque_max_Nm);
  const char* names[] = {"hip", "knee", "ankle"};
  for (std::size_t j = 0; j < 3; ++j) {
    for (const auto& [what, l] : {std::pair{"robot alone", &alone}, std::pair{"with the leg", &with_leg}}) {
      const SoftStopJointBound& b = l->joint[j];
      const double up = b.budget_up_Nm / b.inertia_kg_m2[j], down = b.budget_down_Nm / b.inertia_kg_m2[j];
      std::printf("[figures] %s %s: budget towards max %.1f N m, towards min %.1f N m, |M_jj| <= %.3f kg m^2: "
                  "%.1f / %.1f rad/s^2\n", names[j], what, b.budget_up_Nm, b.budget_down_Nm, b.inertia_kg_m2[j], up, down);
    }
    EXPECT_LE(with_leg.joint[j].budget_up_Nm, alone.joint[j].budget_up_Nm + 1e-9);
    EXPECT_LE(with_leg.joint[j].budget_down_Nm, alone.joint[j].budget_down_Nm + 1e-9);
    EXPECT_GE(with_leg.joint[j].inertia_kg_m2[j], alone.joint[j].inertia_kg_m2[j] - 1e-12);
  }
}

}  // namespace
}  // namespace llrr::firmware
