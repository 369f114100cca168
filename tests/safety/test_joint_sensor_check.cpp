// Joint-side sensors: the raw -> angle conversion, referencing the motor encoders to them, and
// the supervisor's cross-check (mismatch, lost), against the synthetic world.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "firmware/config/board_config.h"
#include "firmware/estimation/joint_estimator.h"
#include "firmware/referencing/joint_sensor_referencing.h"
#include "firmware/referencing/start_referencing.h"
#include "tests/safety/synthetic_world.h"

namespace llrr::firmware {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kLsb = 2.0 * std::numbers::pi / 16384.0;

// The sensor's formula written out on its own: raw = zero + dir round(q 2^14 / 2pi) mod 2^14.
int raw_by_hand(int zero, int dir, double q) {
  const long c = std::lround(q * 16384.0 / (2.0 * std::numbers::pi));
  return static_cast<int>(((zero + dir * c) % 16384 + 16384) % 16384);
}

TEST(JointSensorGeometry, TheShippedBoardMapsItsWholeHardRangeWithoutAWrap) {
  const BoardConfig b = load_board_config(std::string(LLRR_SOURCE_DIR) + "/boards/llrr-controller/board.yaml");
  ASSERT_TRUE(b.joint_sensors.has_value());
  const JointSensorGeometry g = joint_sensor_geometry(b);
  ASSERT_TRUE(g.present);
  for (std::size_t j = 0; j < 3; ++j) {
    const JointSafetyLimits& l = b.limits.joints[j];
    int prev = -1;
    // The hard range and 10 deg beyond (the end stops sit a few degrees past it).
    for (double q = l.hard_min_rad - 10 * kDeg; q <= l.hard_max_rad + 10 * kDeg; q += 0.01 * kDeg) {
      const int raw = raw_by_hand(b.joint_sensors->zero_offset_counts[j], b.joint_sensors->direction[j], q);
      EXPECT_GE(raw, prev) << "raw wraps inside the range of joint " << j << " at " << q / kDeg;
      prev = raw;
      EXPECT_NEAR(joint_sensor_angle_rad(g.joints[j], static_cast<std::uint16_t>(raw)), q, 0.5 * kLsb + 1e-12);
    }
  }
}

TEST(JointSensorGeometry, AReadingThatWrapsInsideTheRangeStillMeansOneAngle) {
  JointSensorJoint js;
  js.zero_offset_counts = 0;  // the raw reading wraps at q = 0, inside a hip range of [-105, 5] deg
  js.direction = -1;
  js.window_centre_rad = -50 * kDeg;
  for (double q = -115 * kDeg; q <= 15 * kDeg; q += 0.1 * kDeg) {
    const auto raw = static_cast<std::uint16_t>(raw_by_hand(0, -1, q));
    EXPECT_NEAR(joint_sensor_angle_rad(js, raw), q, 0.5 * kLsb + 1e-12) << q / kDeg;
  }
}

TEST(JointSensorReferencing, SetsTheMotorOffsetsFromAnUnknownCountWhenEveryJointHasReported) {
  EstimatorConfig ec;
  ec.direction = {1, -1, 1};
  JointSensorGeometry g;
  g.present = true;
  for (auto& j : g.joints) j.window_centre_rad = 0.0;
  JointSensorReferencer ref;
  ref.configure(g, ec);
  const std::array<double, 3> q{-0.7, 0.3, 1.2};
  const std::array<std::int32_t, 3> counts{2147483000, -5, -2147000000};  // anything
  hal::Feedback fb{};
  for (std::size_t j = 0; j < 3; ++j) {
    fb.joints[j].encoder_counts = counts[j];
    fb.joints[j].fresh = true;
    fb.joints[j].joint_sensor_raw = static_cast<std::uint16_t>(raw_by_hand(0, 1, q[j]));
    fb.joints[j].joint_sensor_ok = true;
  }
  // The hip reports, the knee reports not-ok, the ankle nothing: not referenced yet.
  fb.joints[0].joint_sensor_fresh = true;
  fb.joints[1].joint_sensor_fresh = true;
  fb.joints[1].joint_sensor_ok = false;
  EXPECT_FALSE(ref.update(fb));
  EXPECT_TRUE(ref.referenced(0));
  EXPECT_TRUE(ref.reported_not_ok(1));
  fb.joints[0].joint_sensor_fresh = false;
  fb.joints[1].joint_sensor_ok = true;
  fb.joints[2].joint_sensor_fresh = true;
  EXPECT_TRUE(ref.update(fb));
  // The estimator with those offsets reads the joint sensors' angles (to half a count).
  ec.zero_offset_counts = ref.zero_offset_counts();
  JointEstimator est(ec);
  est.reset(fb);
  const JointState s = est.update(fb, 1e-3);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(s.q_rad[static_cast<Eigen::Index>(j)], q[j], 0.5 * kLsb + 1e-4) << j;
}

JointSensorGeometry sensors(double tolerance_deg) {
  JointSensorGeometry g;
  g.present = true;
  for (auto& j : g.joints) j.tolerance_rad = tolerance_deg * kDeg;
  g.lost_timeout_ns = 20'000'000;
  return g;
}

TEST(JointSensorCrossCheck, AnOffsetJumpIsAMismatchAtTheFirstSampleThatShowsIt) {
  test::SyntheticWorld w(SafetyLimits{}, true, sensors(1.0));
  ASSERT_TRUE(w.configured);
  ASSERT_TRUE(w.run());
  w.steps(20);
  EXPECT_FALSE(w.sup.latched());
  w.js_offset_rad[1] = 2.0 * kDeg;
  // The knee samples when cycle % 5 == 1: the jump shows within 5 cycles, and is seen there.
  const int cycles = w.cycles_until_fault(10);
  ASSERT_GT(cycles, 0);
  EXPECT_LE(cycles, 5);
  EXPECT_EQ(w.cycle % 5, 1);
  EXPECT_EQ(w.sup.first_fault().code, FaultCode::kJointSensorMismatch);
  EXPECT_EQ(w.sup.first_fault().joint, 1);
  EXPECT_NEAR(w.sup.first_fault().value, 2.0 * kDeg, kLsb);
  EXPECT_EQ(fault_reaction(FaultCode::kJointSensorMismatch), FaultReaction::kImmediateDisable);
  // A 2 deg step in one 5 ms sample is beyond the joint's 3 rad/s x 1.5 (1.3 deg, plus half
  // the tolerance): the sensor's jump (test_channel_diagnosis.cpp). The knee holds on its motor
  // encoder, hip and ankle stop and then hold.
  EXPECT_EQ(w.sup.first_fault().diagnosis, ChannelDiagnosis::kJointSensorJump);
  EXPECT_EQ(w.sup.first_fault().category, StopCategory::k2);
  EXPECT_TRUE(w.verdict.joint_enabled[0] && w.verdict.joint_enabled[1] && w.verdict.joint_enabled[2]);
  for (int i = 0; i < 1000 && w.sup.state() == SafetyState::kStopping; ++i) w.step();
  EXPECT_EQ(w.sup.state(), SafetyState::kFault);
  EXPECT_TRUE(w.sup.holding());
  // Latched; the reset is refused while the two still disagree, accepted once they agree.
  w.steps(7);
  EXPECT_FALSE(w.sup.reset());
  w.js_offset_rad[1] = 0.0;
  w.steps(6);
  EXPECT_TRUE(w.sup.reset());
}

TEST(JointSensorCrossCheck, WithinTheToleranceIsNoFaultAtAnySpeedOrInAHold) {
  test::SyntheticWorld w(SafetyLimits{}, true, sensors(1.0));
  ASSERT_TRUE(w.run());
  w.js_offset_rad = {0.9 * kDeg, -0.9 * kDeg, 0.9 * kDeg};
  w.steps(100);  // a hold
  w.qd_rad_s << 0.5, -0.5, 0.2;
  w.steps(200);
  EXPECT_FALSE(w.sup.latched());
  EXPECT_EQ(w.sup.fault_count(), 0u);
}

TEST(JointSensorCrossCheck, AStuckSensorIsAMismatchOnceTheJointHasMovedPastTheTolerance) {
  test::SyntheticWorld w(SafetyLimits{}, true, sensors(1.0));
  ASSERT_TRUE(w.run());
  w.js_stuck[2] = true;
  w.qd_rad_s << 0.0, 0.0, 10.0 * kDeg;  // 1 deg in 100 cycles
  int cycles = w.cycles_until_fault(200);
  ASSERT_GT(cycles, 0);
  EXPECT_EQ(w.sup.first_fault().code, FaultCode::kJointSensorMismatch);
  EXPECT_EQ(w.sup.first_fault().joint, 2);
  // Moved 1 deg after 100 cycles; seen by the first ankle sample after (within 5 cycles, + a count).
  EXPECT_GE(cycles, 95);
  EXPECT_LE(cycles, 106);
}

TEST(JointSensorCrossCheck, NotOkOrSilenceIsALostSensor) {
  {
    test::SyntheticWorld w(SafetyLimits{}, true, sensors(1.0));
    ASSERT_TRUE(w.run());
    w.js_not_ok[0] = true;
    const int cycles = w.cycles_until_fault(10);
    EXPECT_GT(cycles, 0);
    EXPECT_LE(cycles, 5);
    EXPECT_EQ(w.sup.first_fault().code, FaultCode::kJointSensorLost);
    EXPECT_EQ(w.sup.first_fault().value, 0.0);  // not-ok, not an age
  }
  {
    test::SyntheticWorld w(SafetyLimits{}, true, sensors(1.0));
    ASSERT_TRUE(w.run());
    w.steps(2);
    const long silent_from = w.cycle;
    w.js_silent[0] = true;
    const int cycles = w.cycles_until_fault(40);
    ASSERT_GT(cycles, 0);
    EXPECT_EQ(w.sup.first_fault().code, FaultCode::kJointSensorLost);
    // Its last sample was at most 5 cycles before; lost 20 ms later, in the next cycle.
    const long since_last = w.cycle - (silent_from - (silent_from % 5));
    EXPECT_EQ(since_last, 21);
  }
}

TEST(JointSensorCrossCheck, AMismatchAtRestIsRecordedAndRefusesTheEnable) {
  test::SyntheticWorld w(SafetyLimits{}, true, sensors(1.0));
  w.js_offset_rad[0] = -3.0 * kDeg;
  w.steps(6);
  EXPECT_TRUE(w.sup.latched());
  EXPECT_EQ(w.sup.first_fault().code, FaultCode::kJointSensorMismatch);
  EXPECT_FALSE(w.sup.request_enable());
  EXPECT_EQ(w.sup.enable_block().why, EnableRefusal::kLatched);
}

TEST(JointSensorCrossCheck, ABoardWithoutJointSensorsChecksNothing) {
  test::SyntheticWorld w;  // no joint sensors: their fields stay as they are (never fresh)
  ASSERT_TRUE(w.run());
  w.steps(100);
  EXPECT_EQ(w.sup.fault_count(), 0u);
}

}  // namespace
}  // namespace llrr::firmware
