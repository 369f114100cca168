// The drive-feasibility check (firmware/exercise/feasibility.h) against expectations worked out
// by hand from the paper's parameters (Gam et al., Table 2), not from the code under test.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <numbers>

#include "firmware/config/board_config.h"
#include "firmware/exercise/exercise.h"
#include "firmware/exercise/exercise_limits.h"
#include "firmware/exercise/exercise_player.h"
#include "firmware/exercise/feasibility.h"
#include "firmware/exercise/joint_names.h"
#include "sim/dynamics/newton_euler.h"

namespace llrr::firmware {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kPi = std::numbers::pi;
// The paper's values, written out here so the expectations do not come from RobotParams.
constexpr double kG = 9.81;
constexpr double m1 = 3.2, l1 = 0.40, a1 = 0.200;
constexpr double m2 = 3.1, l2 = 0.48, a2 = 0.240;
constexpr double m3 = 0.25, l3 = 0.33, a3 = 0.165;
constexpr double kKg = 19.0, kKm = 0.08, kR = 1.2, kKe = 0.287, kIm = 0.000025;
constexpr double kFc = 0.8, kB = 1.2;

const std::string kBoardStanding = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";
const std::string kBoardSupine = std::string(LLRR_SOURCE_DIR) + "/boards/sim/supine.yaml";

// A test plan given directly in MODEL angles: q(t) = q0 + qd0 t + qdd0 t^2 / 2 for duration_s.
// Started where it starts, so there is no soft start.
class ModelPlayer final : public ExercisePlayer {
 public:
  ModelPlayer(const std::string& name, const Posture& posture, const Vec3& q0, const Vec3& qd0 = Vec3::Zero(),
              const Vec3& qdd0 = Vec3::Zero(), double duration_s = 1.0)
      : ExercisePlayer(exercise(name), posture, default_exercise_limits(posture)),
        q0_(q0), qd0_(qd0), qdd0_(qdd0), duration_s_(duration_s) {
    plan_soft_start(q0, default_exercise_limits(posture));
  }

 protected:
  Sample3 motion(double t_s) const noexcept override {
    const double t = std::min(std::max(t_s, 0.0), duration_s_);
    Sample3 m;
    m.pos = q0_ + qd0_ * t + 0.5 * qdd0_ * t * t;
    m.vel = qd0_ + qdd0_ * t;
    m.acc = qdd0_;
    return posture().to_anatomical(m);
  }
  double motion_duration_s() const noexcept override { return duration_s_; }

 private:
  static Exercise exercise(const std::string& name) {
    Exercise e;
    e.name = name;
    e.source = "test";
    return e;
  }
  Vec3 q0_, qd0_, qdd0_;
  double duration_s_;
};

DriveFeasibilityLimits paper_limits(double voltage_margin, double current_max_A = 22.0) {
  DriveFeasibilityLimits l;
  l.supply_V = 24.0;
  l.voltage_margin = voltage_margin;
  l.current_max_A = {current_max_A, 15.0, 10.0};
  l.current_margin = 0.9;
  return l;
}

std::string one_decimal(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", v);
  return buf;
}

// --- (1) static holds: U = R (G + Fc) / (Kg Km), i = (G + Fc) / (Kg Km) -------------------------

TEST(DriveFeasibility, StandingHangingLegNeedsOnlyTheFootsWeightAndFriction) {
  // Thigh and shank hang straight down (no lever); the foot points forward along +x, so each
  // joint holds only the foot: G1 = G2 = G3 = g m3 a3 = 0.40 N m.
  const Vec3 q(-kPi / 2, 0.0, kPi / 2);
  const ModelPlayer p("hold", Posture::standing(), q);
  const auto d = drive_demand(p, llrr::sim::RobotParams{});
  const double i = (kG * m3 * a3 + kFc) / (kKg * kKm);  // 0.79 A
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(d[j].current_A.value, i, 1e-6) << kJointNames[j];
    EXPECT_NEAR(d[j].voltage_V.value, kR * i, 1e-6) << kJointNames[j];
  }
  EXPECT_EQ(check_drive_feasibility(p, llrr::sim::RobotParams{}, paper_limits(0.9), "standing"), std::nullopt);
}

TEST(DriveFeasibility, SupineStraightHorizontalLegIsBeyondNinetyPercentOfTheSupply) {
  // q = 0: thigh, shank and foot all along +x. Gravity levers about each joint:
  const double g1 = kG * (m1 * a1 + m2 * (l1 + a2) + m3 * (l1 + l2 + a3));  // 28.3 N m
  const double g2 = kG * (m2 * a2 + m3 * (l2 + a3));                       // 8.9 N m
  const double g3 = kG * m3 * a3;                                          // 0.40 N m
  const std::array<double, 3> i{(g1 + kFc) / (kKg * kKm), (g2 + kFc) / (kKg * kKm), (g3 + kFc) / (kKg * kKm)};
  ASSERT_NEAR(g1, 28.3, 0.05);
  ASSERT_NEAR(i[0], 19.15, 0.01);  // under 90 % of 22 A = 19.8 A ...
  ASSERT_NEAR(kR * i[0], 22.98, 0.01);  // ... but over 90 % of 24 V = 21.6 V

  const ModelPlayer p("straight-leg", Posture::supine(), Vec3::Zero());
  const auto d = drive_demand(p, llrr::sim::RobotParams{});
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(d[j].current_A.value, i[j], 1e-6) << kJointNames[j];
    EXPECT_NEAR(d[j].voltage_V.value, kR * i[j], 1e-6) << kJointNames[j];
  }
  const auto msg = check_drive_feasibility(p, llrr::sim::RobotParams{}, paper_limits(0.9), "supine");
  ASSERT_TRUE(msg.has_value());
  EXPECT_THAT(*msg, AllOf(StartsWith("exercise 'straight-leg' is beyond the hip drive in the supine posture: "),
                          HasSubstr("it needs " + one_decimal(kR * i[0]) + " V"),
                          HasSubstr("(limit 90 % of the 24 V supply = 21.6 V)"),
                          HasSubstr("and " + one_decimal(i[0]) + " A at t = 0.000 s during the exercise"),
                          HasSubstr("model q = (0.000, 0.000, 0.000) rad")));
  // The whole supply (no voltage margin) would do it, and the current is within 90 % of 22 A.
  EXPECT_EQ(check_drive_feasibility(p, llrr::sim::RobotParams{}, paper_limits(1.0), "supine"), std::nullopt);
  // With a 20 A limit (18 A at 90 %) it is the current that refuses.
  const auto cur = check_drive_feasibility(p, llrr::sim::RobotParams{}, paper_limits(1.0, 20.0), "supine");
  ASSERT_TRUE(cur.has_value());
  EXPECT_THAT(*cur, AllOf(HasSubstr("beyond the hip drive"), HasSubstr("it needs " + one_decimal(i[0]) + " A"),
                          HasSubstr("(limit 90 % of the hip current limit 20 A = 18.0 A)"),
                          HasSubstr("and " + one_decimal(kR * i[0]) + " V")));
}

// --- motion: inertia (links + Kg^2 Im), viscous friction and back-EMF ---------------------------

TEST(DriveFeasibility, RigidRotationOfTheStraightLegWithoutGravity) {
  // The straight leg (q2 = q3 = 0) turned as one body about the hip, gravity off: the hip needs
  // (I_leg + Kg^2 Im) qdd + b qd + Fc sign(qd); U = R i + Ke Kg qd. (Radial forces only at the
  // knee and ankle of a straight leg at constant speed, so no centrifugal torque at the hip.)
  const double i_leg = m1 * l1 * l1 / 12 + m1 * a1 * a1 + m2 * l2 * l2 / 12 + m2 * (l1 + a2) * (l1 + a2) +
                       m3 * l3 * l3 / 12 + m3 * (l1 + l2 + a3) * (l1 + l2 + a3);
  const double j_hip = i_leg + kKg * kKg * kIm;
  llrr::sim::RobotParams robot;
  robot.gravity_m_s2 = {0.0, 0.0};

  // Constant speed 1 rad/s for 0.5 s: tau = b + Fc = 2.0 N m, i = 1.32 A, U = 1.58 + 5.45 V.
  const ModelPlayer steady("turn", Posture::supine(), Vec3::Zero(), Vec3(1.0, 0.0, 0.0), Vec3::Zero(), 0.5);
  const auto ds = drive_demand(steady, robot, false);
  const double i_s = (kB * 1.0 + kFc) / (kKg * kKm);
  EXPECT_NEAR(ds[0].current_A.value, i_s, 1e-6);
  EXPECT_NEAR(ds[0].voltage_V.value, kR * i_s + kKe * kKg * 1.0, 1e-6);

  // Uniform acceleration 2 rad/s^2 from rest for 0.5 s: the peak is at the end (qd = 1 rad/s);
  // L di/dt = L (b qdd) / (Kg Km) adds 4 mV.
  const ModelPlayer accel("spin-up", Posture::supine(), Vec3::Zero(), Vec3::Zero(), Vec3(2.0, 0.0, 0.0), 0.5);
  const auto da = drive_demand(accel, robot, false);
  const double i_a = (j_hip * 2.0 + kB * 1.0 + kFc) / (kKg * kKm);
  const double l_didt = 0.0026 * kB * 2.0 / (kKg * kKm);
  EXPECT_NEAR(da[0].current_A.value, i_a, 1e-6);
  EXPECT_NEAR(da[0].current_A.t_s, 0.5, 1e-9);
  EXPECT_NEAR(da[0].voltage_V.value, kR * i_a + kKe * kKg * 1.0 + l_didt, 1e-6);
}

// --- (2) the built-ins on the sim boards --------------------------------------------------------

struct BoardRun {
  BoardConfig board;
  std::unique_ptr<ExercisePlayer> player;
  DriveFeasibilityLimits limits;
};

// As the session plans it: from the posture's anatomical neutral (where the plant starts).
BoardRun on_board(const std::string& board_path, const std::string& exercise) {
  BoardRun r;
  r.board = load_board_config(board_path);
  const Posture posture = *Posture::from_name(r.board.posture);
  r.player = compile_exercise(load_exercise(exercise), posture, default_exercise_limits(posture),
                              posture.to_model_rad(Vec3::Zero()));
  // What run_session() checks: the struct's default margins, the board's supply and currents.
  r.limits.supply_V = r.board.supply_V;
  for (std::size_t j = 0; j < 3; ++j) r.limits.current_max_A[j] = r.board.limits.joints[j].current_max_A;
  return r;
}

// The figures for the record: the plan's peaks (what is checked) and, apart, the soft stops'.
void print_demand(const std::string& label, const BoardRun& r) {
  const auto plan = drive_demand(*r.player, r.board.robot, false);
  const auto all = drive_demand(*r.player, r.board.robot, true);
  for (std::size_t j = 0; j < 3; ++j) {
    std::printf("[figures] %-18s %-5s plan: %5.1f V at t = %6.3f s, %5.1f A at t = %6.3f s;"
                " with soft stops: %5.1f V, %5.1f A\n",
                label.c_str(), kJointNames[j], plan[j].voltage_V.value, plan[j].voltage_V.t_s,
                plan[j].current_A.value, plan[j].current_A.t_s, all[j].voltage_V.value, all[j].current_A.value);
  }
}

// The standing board's robot alone (a commissioning model): with the reference patient's leg
// in the model, cpm-hip and the full gait are refused at the hip (tests/closed_loop).
TEST(DriveFeasibility, BuiltInsFitTheStandingRobotAlone) {
  for (const char* name : {"cpm-knee", "cpm-hip", "cpm-ankle", "gait"}) {
    const BoardRun r = on_board(kBoardStanding, name);
    print_demand(std::string("standing ") + name, r);
    EXPECT_EQ(check_drive_feasibility(*r.player, r.board.robot, r.limits, r.board.posture), std::nullopt) << name;
  }
}

// Lying, the hip holds the straight leg with 18.9 A, 94.5 % of its drive's 20 A stall current:
// above 90 % of any current limit that sits below the stall current (the board's 19.5 A), so
// the supine board refuses it. With the former 22 A limit (above the stall current, so it
// could never trip on a held joint) it fitted, the voltage being the tighter margin.
TEST(DriveFeasibility, CpmKneeIsBeyondTheHipCurrentOnTheSupineBoard) {
  BoardRun r = on_board(kBoardSupine, "cpm-knee");
  print_demand("supine cpm-knee", r);
  const auto refused = check_drive_feasibility(*r.player, r.board.robot, r.limits, r.board.posture);
  ASSERT_TRUE(refused.has_value());
  EXPECT_THAT(*refused, AllOf(HasSubstr("beyond the hip drive in the supine posture: it needs 18.9 A"),
                              HasSubstr("(limit 90 % of the hip current limit 19.5 A = 17.6 A)")));
  r.limits.current_max_A[0] = 22.0;
  EXPECT_EQ(check_drive_feasibility(*r.player, r.board.robot, r.limits, r.board.posture), std::nullopt);
  // Its worst point is holding the straight leg with the foot perpendicular (q = (0, 0, 90 deg)):
  // G1 = g (m1 a1 + m2 (l1 + a2) + m3 (l1 + l2)), at rest (Fc counted against the drive).
  const double i_hold = (kG * (m1 * a1 + m2 * (l1 + a2) + m3 * (l1 + l2)) + kFc) / (kKg * kKm);  // 18.9 A
  // Without the inductance the voltage is R i exactly (the hip never moves: no back-EMF) ...
  llrr::sim::RobotParams no_l = r.board.robot;
  for (auto& drive : no_l.drives) drive.inductance_H = 0.0;
  const auto d0 = drive_demand(*r.player, no_l, false);
  EXPECT_NEAR(d0[0].current_A.value, i_hold, 1e-6);
  EXPECT_NEAR(d0[0].voltage_V.value, kR * i_hold, 1e-6);  // 22.66 V: 94.4 % of 24 V
  // ... and L di/dt (the hip current changing as the shank swings) adds only millivolts.
  const auto d = drive_demand(*r.player, r.board.robot, false);
  EXPECT_NEAR(d[0].current_A.value, i_hold, 1e-6);
  EXPECT_GE(d[0].voltage_V.value, kR * i_hold - 1e-6);
  EXPECT_LT(d[0].voltage_V.value, kR * i_hold + 0.05);
  // So a 90 % margin would refuse it (and any exercise that starts from the supine neutral).
  DriveFeasibilityLimits ninety = r.limits;
  ninety.voltage_margin = 0.9;
  EXPECT_NE(check_drive_feasibility(*r.player, r.board.robot, ninety, r.board.posture), std::nullopt);
}

TEST(DriveFeasibility, SoftStopsAreReportedButNotRefusedOn) {
  // Braking the knee from mid-sweep loads the hip through the coupling inertia M12: beyond
  // the 24 V supply for a moment, yet the plan itself fits (see feasibility.h for why).
  BoardRun r = on_board(kBoardSupine, "cpm-knee");
  r.limits.current_max_A[0] = 22.0;  // the former limit: the voltage alone decides (see above)
  const auto with_stops = drive_demand(*r.player, r.board.robot, true);
  EXPECT_GT(with_stops[0].voltage_V.value, r.board.supply_V);
  EXPECT_GE(with_stops[0].voltage_V.stop_t0_s, 0.0);
  EXPECT_EQ(check_drive_feasibility(*r.player, r.board.robot, r.limits, r.board.posture), std::nullopt);
}

TEST(DriveFeasibility, GaitIsBeyondTheHipOnTheSupineBoard) {
  BoardRun r = on_board(kBoardSupine, "gait");
  r.limits.current_max_A[0] = 22.0;  // the former limit: the voltage alone decides (see above)
  print_demand("supine gait", r);
  const auto msg = check_drive_feasibility(*r.player, r.board.robot, r.limits, r.board.posture);
  ASSERT_TRUE(msg.has_value());
  std::printf("[message] %s\n", msg->c_str());
  EXPECT_THAT(*msg, AllOf(StartsWith("exercise 'gait' is beyond the hip drive in the supine posture: it needs "),
                          HasSubstr(" V (limit 95 % of the 24 V supply = 22.8 V) and "),
                          HasSubstr("during the exercise")));
  const auto d = drive_demand(*r.player, r.board.robot, false);
  EXPECT_GT(d[0].voltage_V.value, r.board.supply_V);
}

// The hip's peak in supine gait, recomputed from the generic Newton-Euler formulation
// (sim/dynamics/newton_euler.h, independent of the closed form the check uses) and the drive
// equations written out here: coupling, Coriolis and the rotor all agree.
TEST(DriveFeasibility, GaitPeakAgreesWithNewtonEuler) {
  const BoardRun r = on_board(kBoardSupine, "gait");
  const auto d = drive_demand(*r.player, r.board.robot, false);
  const llrr::sim::RobotParams& robot = r.board.robot;
  const Eigen::Vector3d g(robot.gravity_m_s2[0], robot.gravity_m_s2[1], 0.0);
  auto hip_current = [&](double t, bool with_coulomb) {
    const Sample3 m = r.player->nominal(t);
    double tau = llrr::sim::generic::inverse_dynamics(robot, g, m.pos, m.vel, m.acc)[0] +
                 kKg * kKg * kIm * m.acc[0] + kB * m.vel[0];
    if (with_coulomb) tau += kFc * (m.vel[0] >= 0.0 ? 1.0 : -1.0);
    return tau / (kKg * kKm);
  };
  const double t = d[0].voltage_V.t_s;
  const Sample3 m = r.player->nominal(t);
  ASSERT_GT(std::abs(m.vel[0]), 0.01);  // moving: friction is Fc sign(qd)
  const double i = hip_current(t, true);
  const double didt = (hip_current(t, false) - hip_current(t - 0.001, false)) / 0.001;
  const double u = kR * i + kKe * kKg * m.vel[0] + 0.0026 * didt;
  EXPECT_NEAR(d[0].voltage_V.value, std::abs(u), 1e-6);
}

// --- (3) heat: the winding estimate along the plan ---------------------------------------------

// A constant current i through a winding with R(T) = R0 (1 + alpha (T - Tr)) obeys the linear
// ODE dT/dt = a T + b, a = (i^2 R0 alpha - 1/Rth) / C, b = (i^2 R0 (1 - alpha Tr) + Ta/Rth) / C,
// so T(t) = -b/a + (T0 + b/a) e^(a t): the supine straight-leg hold, worked out here.
TEST(DriveFeasibility, HoldHeatsTheWindingAsTheClosedForm) {
  const double g1 = kG * (m1 * a1 + m2 * (l1 + a2) + m3 * (l1 + l2 + a3));
  const double i = (g1 + kFc) / (kKg * kKm);  // 19.15 A
  WindingThermalSettings w;
  w.thermal_resistance_K_W = 3.0;
  w.time_constant_s = 60.0;
  w.ambient_C = 40.0;
  const double c = w.time_constant_s / w.thermal_resistance_K_W;
  const double a = (i * i * kR * w.copper_alpha_per_K - 1.0 / w.thermal_resistance_K_W) / c;
  const double b = (i * i * kR * (1.0 - w.copper_alpha_per_K * w.resistance_ref_C) + w.ambient_C / w.thermal_resistance_K_W) / c;
  auto temperature = [&](double t) { return -b / a + (w.ambient_C + b / a) * std::exp(a * t); };
  const double t_trip = std::log((w.trip_C() + b / a) / (w.ambient_C + b / a)) / a;
  ASSERT_GT(a, 0.0);  // above ~9 A this winding has no equilibrium: it heats until it trips
  ASSERT_NEAR(t_trip, 3.93, 0.01);

  DriveFeasibilityLimits limits = paper_limits(1.0);
  limits.winding = w;
  // Short of the trip: the predicted peak is the closed form's temperature at the end.
  {
    const ModelPlayer p("straight-leg", Posture::supine(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 3.0);
    std::array<double, 3> peak{};
    FeasibilityOptions o;
    o.peak_winding_C = &peak;
    EXPECT_EQ(check_drive_feasibility(p, llrr::sim::RobotParams{}, limits, "supine", o), std::nullopt);
    // Forward Euler at 1 ms on a ~4 s exponential: within 0.1 K.
    EXPECT_NEAR(peak[0], temperature(3.0), 0.1);
  }
  // Past it: refused, at the closed form's trip time; a hold before the plan counts too.
  for (const double hold_s : {0.0, 1.0}) {
    const ModelPlayer p("straight-leg", Posture::supine(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 6.0);
    FeasibilityOptions o;
    o.hold_before_s = hold_s;
    const auto msg = check_drive_feasibility(p, llrr::sim::RobotParams{}, limits, "supine", o);
    ASSERT_TRUE(msg.has_value());
    char at[64];
    std::snprintf(at, sizeof at, "at t = %.1f s", t_trip - hold_s);
    EXPECT_THAT(*msg, AllOf(StartsWith("exercise 'straight-leg' would overheat the hip motor in the supine posture: "),
                            HasSubstr("from 40 C) reaches the 145 C trip (winding limit 155 C - 10 K margin)"),
                            HasSubstr(at), HasSubstr("a shorter, slower or smaller exercise heats less")))
        << "closed-form trip at " << t_trip << " s";
  }
  // Without the board's thermal settings nothing is predicted (the voltage and current fit).
  const ModelPlayer p("straight-leg", Posture::supine(), Vec3::Zero(), Vec3::Zero(), Vec3::Zero(), 6.0);
  EXPECT_EQ(check_drive_feasibility(p, llrr::sim::RobotParams{}, paper_limits(1.0), "supine"), std::nullopt);
}

// The middle copies of a repeating plan take the first copy's currents: the same prediction as
// walking every repetition, at any number of them.
TEST(DriveFeasibility, HeatOfSkippedRepetitionsEqualsTheExhaustiveWalk) {
  BoardRun r = on_board(kBoardStanding, "cpm-knee");
  Exercise ex = load_exercise("cpm-knee");
  const Posture posture = *Posture::from_name(r.board.posture);
  r.limits.winding = r.board.limits.winding;
  r.limits.winding->time_constant_s = 600.0;  // slow: the estimate keeps rising over the copies
  for (const int reps : {3, 12}) {
    ex.cpm.repetitions = reps;
    const auto p = compile_exercise(ex, posture, default_exercise_limits(posture), posture.to_model_rad(Vec3::Zero()));
    std::array<double, 3> bounded{}, all{};
    std::uint64_t n_bounded = 0, n_all = 0;
    FeasibilityOptions fb;
    fb.peak_winding_C = &bounded;
    fb.plan_samples = &n_bounded;
    FeasibilityOptions fa = fb;
    fa.exhaustive = true;
    fa.peak_winding_C = &all;
    fa.plan_samples = &n_all;
    EXPECT_EQ(check_drive_feasibility(*p, r.board.robot, r.limits, r.board.posture, fb), std::nullopt);
    EXPECT_EQ(check_drive_feasibility(*p, r.board.robot, r.limits, r.board.posture, fa), std::nullopt);
    if (reps > 3) {
      EXPECT_LT(n_bounded, n_all);  // copies were skipped ...
    }
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_GT(bounded[j], r.limits.winding->ambient_C) << kJointNames[j];
      EXPECT_NEAR(bounded[j], all[j], 1e-6) << kJointNames[j] << " at " << reps;  // ... and heat the same
    }
  }
}

}  // namespace
}  // namespace llrr::firmware
