// Referencing and the joint-sensor cross-check in closed loop: the firmware against the plant
// behind a world with incremental motor encoders and joint-side sensors (joint_sensor_world.h).
// The session must find the joints from an arbitrary encoder count, run as in the kind world,
// and catch a stuck or jumping joint sensor, a slipping gear and a frozen motor encoder during
// a hold within 5 cycles of the first joint-sensor sample that shows them.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <array>
#include <numbers>
#include <random>
#include <string>
#include <vector>

#include "firmware/app/session.h"
#include "firmware/config/board_config.h"
#include "tests/closed_loop/joint_sensor_world.h"
#include "tests/closed_loop/world_support.h"
#include "hal/angle_counts.h"

namespace llrr::firmware {
namespace {

const std::string kBoard = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";
constexpr double kDeg = std::numbers::pi / 180.0;
// Counters at power-up far from anything the board's zero offsets suggest; the hip's wraps
// (int32) a few degrees into the exercise's range.
constexpr std::array<std::int32_t, 3> kStartCounts{2147480000, -123456789, 987654321};

// Calls `at(t_s, world)` after every cycle, and records the truth.
class Probe final : public SessionProbe {
 public:
  std::function<void(double, test::JointSensorWorld&)> at;
  test::JointSensorWorld* world = nullptr;
  std::vector<std::array<double, 3>> truth;
  void cycle_done(std::uint64_t, double t_s, Supervisor&, hal::PlantHardware*) noexcept override {
    if (world == nullptr) return;
    truth.push_back({world->true_q(0), world->true_q(1), world->true_q(2)});
    if (at) at(t_s, *world);
  }
};

// What quantisation can hide of a difference between the two angles: two sensor counts and
// two motor counts at the joint (the referencing sample's and the compared one's).
double quantisation_rad() {
  return 2.0 * hal::rad_per_count(16384.0) + 2.0 * hal::encoder_rad_per_count(4096.0, 19.0);
}

struct Rig {
  SessionOptions o;
  Probe probe;
  double tolerance_deg = 1.0;
  std::function<void(BoardConfig&)> more_edits;

  explicit Rig(const std::string& exercise) {
    o.board_path = kBoard;
    o.exercise = exercise;
    o.probe = &probe;
    o.edit_board = [this](BoardConfig& b) {
      test::give_joint_sensors(b, tolerance_deg);
      if (more_edits) more_edits(b);
    };
    o.wrap_backend = [this](std::unique_ptr<hal::RobotHardware> inner, const BoardConfig& b) {
      auto w = std::make_unique<test::JointSensorWorld>(std::move(inner), b, kStartCounts);
      // A fault "shows" once the reading is off by the tolerance plus what quantisation can
      // hide: two sensor counts and two motor counts at the joint.
      w->shows_rad = tolerance_deg * kDeg + quantisation_rad();
      w->possible_rad = tolerance_deg * kDeg - quantisation_rad();
      probe.world = w.get();
      return w;
    };
  }
  SessionResult run() { return run_session(o); }
};

const SessionFault* first_fault(const SessionResult& r, FaultCode code) {
  for (const SessionFault& f : r.faults) {
    if (f.code == code) return &f;
  }
  return nullptr;
}

// Loop time -> the world's time (its clock starts at the first read, when referencing begins).
double world_time(const SessionResult& r, double loop_t_s) { return loop_t_s + r.referencing->t_s; }

TEST(Referencing, FindsTheJointsFromAnArbitraryEncoderCountAndTheSessionCompletes) {
  Rig rig("cpm-knee");
  const SessionResult r = rig.run();
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
  ASSERT_TRUE(r.referencing.has_value());
  EXPECT_EQ(r.referencing->method, "joint-sensor");
  EXPECT_TRUE(r.referencing->ok);
  // Hip at +0, knee +1, ankle +2 ms: referenced with the ankle's first sample.
  EXPECT_NEAR(r.referencing->t_s, 0.002, 1e-9);
  EXPECT_TRUE(r.faults.empty());
  // The estimate is the truth to half a sensor count (the referencing sample's rounding)
  // plus one motor count, in every cycle.
  const double bound = 0.5 * hal::rad_per_count(16384.0) + hal::encoder_rad_per_count(4096.0, 19.0) + 1e-12;
  ASSERT_EQ(rig.probe.truth.size(), r.telemetry.size());
  double worst = 0.0;
  for (std::size_t k = 0; k < r.telemetry.size(); ++k) {
    for (std::size_t j = 0; j < 3; ++j) {
      worst = std::max(worst, std::fabs(r.telemetry[k].q_rad[j] - rig.probe.truth[k][j]));
    }
  }
  EXPECT_LE(worst, bound);
  // The joint-sensor angles in the telemetry are the truth to a sensor count.
  for (std::size_t k = 10; k < r.telemetry.size(); k += 97) {
    for (std::size_t j = 0; j < 3; ++j) {
      // Held between samples (5 ms): the truth moved by at most 5 ms of the fastest joint.
      EXPECT_NEAR(r.telemetry[k].q_joint_rad[j], rig.probe.truth[k][j], 2.0 * std::numbers::pi / 16384.0 + 0.005 * 1.5)
          << "cycle " << k << " joint " << j;
    }
  }
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_LT(r.rms_error_deg[j], 0.5) << j;
    EXPECT_LT(r.max_error_deg[j], 1.5) << j;
    EXPECT_LT(r.start_step_deg[j], 0.1) << j;
  }
}

TEST(Referencing, GaitCompletesToo) {
  Rig rig(std::string(LLRR_SOURCE_DIR) + "/boards/sim/exercises/gait-70.yaml");
  const SessionResult r = rig.run();
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
  EXPECT_TRUE(r.faults.empty());
  for (std::size_t j = 0; j < 3; ++j) EXPECT_LT(r.rms_error_deg[j], 1.0) << j;
}

// Drives that take 50 ms to enable, a limb away from its rest pose that sags meanwhile: the
// reference follows the measured pose until they are on, so nothing jumps.
TEST(Referencing, NoJumpAtStartThroughA50msEnableDelay) {
  Rig rig("cpm-knee");
  rig.more_edits = [](BoardConfig& b) {
    b.backend.plant.enable_delay_s = 0.05;
    b.backend.plant.initial_q_rad = std::array<double, 3>{-75.0 * kDeg, -20.0 * kDeg, 100.0 * kDeg};
  };
  const SessionResult r = rig.run();
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
  // The limb did sag while the drives were enabling (else the test shows nothing).
  ASSERT_GE(r.telemetry.size(), 60u);
  std::size_t enabled_at = 0;
  while (enabled_at < r.telemetry.size() && r.telemetry[enabled_at].state != static_cast<std::uint8_t>(SafetyState::kEnabled)) {
    ++enabled_at;
  }
  ASSERT_LT(enabled_at, r.telemetry.size());
  EXPECT_GE(r.telemetry[enabled_at].t_s, 0.05);
  double sag = 0.0;
  for (std::size_t j = 0; j < 3; ++j) sag = std::max(sag, std::fabs(r.telemetry[enabled_at].q_rad[j] - r.telemetry[0].q_rad[j]));
  EXPECT_GT(sag / kDeg, 0.1) << "the limb should sag while the drives enable";
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_LT(r.start_step_deg[j], 0.1) << j;
    // And the reference where the output first passes is the measured pose there.
    EXPECT_NEAR(r.telemetry[enabled_at].q_ref_rad[j], r.telemetry[enabled_at].q_rad[j], 0.01 * kDeg) << j;
  }
  // Independently of the cycle's own statistic: the largest step of q_ref in the telemetry.
  for (std::size_t k = 1; k < r.telemetry.size() && r.telemetry[k].t_s < 1.0; ++k) {
    for (std::size_t j = 0; j < 3; ++j) {
      EXPECT_LT(std::fabs(r.telemetry[k].q_ref_rad[j] - r.telemetry[k - 1].q_ref_rad[j]) / kDeg, 0.1) << k;
    }
  }
}

// Seeded start poses within 25 deg of the standing neutral (and 3 deg inside the soft
// limits), counters at arbitrary values, 50 ms enable delay: every session references,
// starts without a jump and completes. (Far from the neutral the limb falls too fast to be
// caught: with the thigh near horizontal it sags at ~1.5 rad/s by the time the drives come
// on, and stopping it takes more than the hip's 22 A: an over-current fault.)
TEST(Referencing, SeededStartPosesReferenceStartWithoutAJumpAndComplete) {
  std::mt19937_64 rng(20261215);
  const BoardConfig board = load_board_config(kBoard);
  const double neutral[] = {-90 * kDeg, 0.0, 90 * kDeg};
  for (int run = 0; run < 8; ++run) {
    std::array<double, 3> q0{};
    for (std::size_t j = 0; j < 3; ++j) {
      const JointSafetyLimits& l = board.limits.joints[j];
      const double lo = std::max(l.soft_min_rad + 3 * kDeg, neutral[j] - 25 * kDeg);
      const double hi = std::min(l.soft_max_rad - 3 * kDeg, neutral[j] + 25 * kDeg);
      q0[j] = std::uniform_real_distribution<double>(lo, hi)(rng);
    }
    Rig rig("cpm-knee");
    rig.more_edits = [q0](BoardConfig& b) {
      b.backend.plant.enable_delay_s = 0.05;
      b.backend.plant.initial_q_rad = q0;
    };
    const SessionResult r = rig.run();
    ASSERT_EQ(r.end, SessionEnd::kCompleted) << "start " << q0[0] / kDeg << ", " << q0[1] / kDeg << ", " << q0[2] / kDeg
                                             << ": " << r.reason;
    EXPECT_EQ(r.referencing->method, "joint-sensor");
    for (std::size_t j = 0; j < 3; ++j) EXPECT_LT(r.start_step_deg[j], 0.1) << run << " " << j;
    // The first cycle's estimate is where the limb really was.
    for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(r.telemetry[0].q_rad[j], rig.probe.truth[0][j], 0.02 * kDeg);
  }
}

// Faults on the knee at t = 1 s, in the sweep of cpm-knee (the knee moves at ~40 deg/s).
void expect_detected_within_5_cycles(const SessionResult& r, const test::JointSensorWorld& w, FaultCode code,
                                     std::size_t joint) {
  ASSERT_EQ(r.end, SessionEnd::kFault) << r.reason;
  ASSERT_FALSE(r.faults.empty());
  EXPECT_EQ(r.faults.front().code, code) << fault_name(r.faults.front().code);
  EXPECT_EQ(r.faults.front().joint, static_cast<int>(joint));
  ASSERT_TRUE(w.first_showing_s(joint).has_value()) << "the fault never showed in a sample";
  const double detect = world_time(r, r.faults.front().t_s);
  const double shows = *w.first_showing_s(joint);
  std::printf("%s: shows at %.4f s, detected at %.4f s (%.0f cycles)\n", fault_name(code), shows, detect,
              (detect - shows) * 1e3);
  EXPECT_LE(detect - shows, 0.005 + 1e-9);
  ASSERT_TRUE(w.first_possible_s(joint).has_value());
  EXPECT_GE(detect, *w.first_possible_s(joint) - 1e-9) << "detected before the reading was off: a false trip";
}

TEST(CrossCheck, StuckJointSensorIsDetectedWithin5Cycles) {
  Rig rig("cpm-knee");
  bool done = false;
  rig.probe.at = [&done](double t, test::JointSensorWorld& w) {
    if (!done && t >= 1.0) done = (w.stick(1), true);
  };
  const SessionResult r = rig.run();
  expect_detected_within_5_cycles(r, *rig.probe.world, FaultCode::kJointSensorMismatch, 1);
}

TEST(CrossCheck, JumpingJointSensorIsDetectedWithin5Cycles) {
  Rig rig("cpm-knee");
  bool done = false;
  rig.probe.at = [&done](double t, test::JointSensorWorld& w) {
    if (!done && t >= 1.0) done = (w.jump(1, 3.0 * kDeg), true);
  };
  const SessionResult r = rig.run();
  expect_detected_within_5_cycles(r, *rig.probe.world, FaultCode::kJointSensorMismatch, 1);
}

// The gear slips: the motor turns (its counts move), the joint and its sensor do not.
TEST(CrossCheck, SlippingGearIsDetectedWithin5Cycles) {
  Rig rig("cpm-knee");
  rig.probe.at = [](double t, test::JointSensorWorld& w) {
    if (t >= 1.0 && !w.first_showing_s(1)) w.slip(1, 10.0 * kDeg, 1.0);
  };
  const SessionResult r = rig.run();
  expect_detected_within_5_cycles(r, *rig.probe.world, FaultCode::kJointSensorMismatch, 1);
}

// A sensor that reports not-ok is lost at its next sample; one that goes silent is lost
// lost_timeout_ms (20) after its last sample.
TEST(CrossCheck, SensorReportingNotOkIsLostAtItsNextSample) {
  Rig rig("cpm-knee");
  double set_at = -1.0;
  rig.probe.at = [&set_at](double t, test::JointSensorWorld& w) {
    if (set_at < 0.0 && t >= 1.0) set_at = t, w.report_not_ok(2, true);
  };
  const SessionResult r = rig.run();
  ASSERT_EQ(r.end, SessionEnd::kFault) << r.reason;
  EXPECT_EQ(r.faults.front().code, FaultCode::kJointSensorLost);
  EXPECT_EQ(r.faults.front().joint, 2);
  // The ankle samples every 5 ms: the first not-ok sample is at most 5 ms after it was set.
  EXPECT_LE(r.faults.front().t_s - set_at, 0.005 + 1e-9);
}

TEST(CrossCheck, SilentSensorIsLostAfterItsTimeout) {
  Rig rig("cpm-knee");
  double set_at = -1.0;
  rig.probe.at = [&set_at](double t, test::JointSensorWorld& w) {
    if (set_at < 0.0 && t >= 1.0) set_at = t, w.silence(0, true);
  };
  const SessionResult r = rig.run();
  ASSERT_EQ(r.end, SessionEnd::kFault) << r.reason;
  EXPECT_EQ(r.faults.front().code, FaultCode::kJointSensorLost);
  EXPECT_EQ(r.faults.front().joint, 0);
  const double dt = r.faults.front().t_s - set_at;
  // Last sample up to 5 ms before it went silent; lost 20 ms after that, within a cycle.
  EXPECT_GT(dt, 0.015 - 1e-9);
  EXPECT_LE(dt, 0.021 + 1e-9);
}

// A motor encoder that freezes during a hold: the reference stands still, so the frozen-
// encoder heuristic (it needs a moving reference) is blind, and a joint that really stays
// put shows nothing anywhere: harmless and undetectable. Once the joint moves (the patient
// pushes), the joint sensor follows it and the motor side does not: a mismatch as soon as the
// joint has moved by the tolerance.
class FreezeAndPush : public SessionProbe {
 public:
  test::JointSensorWorld* world = nullptr;
  double push_Nm = 0.0;
  double frozen_q = 0.0;
  std::optional<double> shows_s;  // loop time of the first knee sample past the tolerance
  double tolerance_rad = 0.0;
  void cycle_done(std::uint64_t, double t_s, Supervisor&, hal::PlantHardware* plant) noexcept override {
    if (t_s >= 1.0 && !frozen_) {
      frozen_ = true;
      frozen_q = world->true_q(1);
      plant->freeze_encoder(1, true);
      if (push_Nm != 0.0) plant->set_external_torque(1, push_Nm);
    }
    const long n = world->samples(1);
    if (frozen_ && n != samples_ && !shows_s && std::fabs(world->true_q(1) - frozen_q) > tolerance_rad) shows_s = t_s;
    samples_ = n;
  }

 private:
  bool frozen_ = false;
  long samples_ = 0;
};

SessionResult hold_with_frozen_knee(double push_Nm, FreezeAndPush& probe, bool robot_alone = false) {
  Rig rig("");
  if (robot_alone) {
    rig.o.world = world_test::derived_world("nominal", "robot_alone", {{"  present: true", "  present: false"}});
    rig.more_edits = [](BoardConfig& b) {
      b.commissioning = true;
      // The session ends where it holds (the world's start pose), so the knee is never moved.
      b.session_end.rest_pose_rad = std::array<double, 3>{-0.5 * std::numbers::pi, 0.0, 0.5 * std::numbers::pi};
    };
  }
  rig.o.duration_s = 3.0;
  rig.o.probe = &probe;
  probe.push_Nm = push_Nm;
  probe.tolerance_rad = rig.tolerance_deg * kDeg + quantisation_rad();
  auto wrap = rig.o.wrap_backend;
  rig.o.wrap_backend = [&probe, wrap](std::unique_ptr<hal::RobotHardware> inner, const BoardConfig& b) {
    auto w = wrap(std::move(inner), b);
    probe.world = static_cast<test::JointSensorWorld*>(w.get());
    return w;
  };
  return run_session(rig.o);
}

TEST(CrossCheck, FrozenMotorEncoderInAHoldIsDetectedOnceTheJointMoves) {
  FreezeAndPush probe;
  const SessionResult r = hold_with_frozen_knee(4.0, probe);
  ASSERT_EQ(r.end, SessionEnd::kFault) << r.reason;
  EXPECT_EQ(r.faults.front().code, FaultCode::kJointSensorMismatch) << fault_name(r.faults.front().code);
  EXPECT_EQ(r.faults.front().joint, 1);
  ASSERT_TRUE(probe.shows_s.has_value());
  std::printf("frozen encoder + 4 N m push: joint past tolerance at %.4f s, detected at %.4f s\n", *probe.shows_s,
              r.faults.front().t_s);
  EXPECT_LE(r.faults.front().t_s - *probe.shows_s, 0.005 + 1e-9);
  EXPECT_EQ(first_fault(r, FaultCode::kEncoderFrozen), nullptr) << "the frozen-encoder heuristic is blind in a hold";
}

// The robot alone (the nominal world without its patient, a commissioning board): nothing
// pushes the held knee, so it stays put. (With the patient's leg, a frozen encoder in a hold
// lets the knee drift under the leg's passive torque, which the check then catches: that is
// FrozenMotorEncoderInAHoldIsDetectedOnceTheJointMoves's case.)
TEST(CrossCheck, FrozenMotorEncoderOfAJointThatStaysPutIsNoFault) {
  FreezeAndPush probe;
  const SessionResult r = hold_with_frozen_knee(0.0, probe, true);
  EXPECT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
  EXPECT_FALSE(probe.shows_s.has_value());
}

TEST(Referencing, ASensorThatNeverReportsRefusesTheSessionNamingIt) {
  Rig rig("cpm-knee");
  auto wrap = rig.o.wrap_backend;
  rig.o.wrap_backend = [wrap](std::unique_ptr<hal::RobotHardware> inner, const BoardConfig& b) {
    auto w = wrap(std::move(inner), b);
    static_cast<test::JointSensorWorld*>(w.get())->silence(2, true);
    return w;
  };
  const SessionResult r = rig.run();
  EXPECT_EQ(r.end, SessionEnd::kRefused);
  EXPECT_EQ(r.exit_code(), 1);
  EXPECT_EQ(r.cycles, 0u);
  EXPECT_NE(r.reason.find("ankle (no fresh sample)"), std::string::npos) << r.reason;
  ASSERT_TRUE(r.referencing.has_value());
  EXPECT_FALSE(r.referencing->ok);
}

}  // namespace
}  // namespace llrr::firmware
