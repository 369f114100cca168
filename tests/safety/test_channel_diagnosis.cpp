// Which of a joint's two position measurements failed (channel_diagnosis.h), and the
// supervisor's reaction to it: a hold on the healthy channel (category 2 in that joint) when
// the data name the failed one, the cut (category 0) when they cannot, or when the healthy one
// fails too. Against the synthetic world: the channels are scripted exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <numbers>
#include <optional>
#include <type_traits>
#include <utility>

#include "firmware/estimation/joint_sensor_estimator.h"
#include "firmware/safety/channel_diagnosis.h"
#include "firmware/safety/supervisor.h"
#include "tests/safety/synthetic_world.h"
#include "tests/support/allocation_counter.h"

namespace llrr::firmware {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kLsb = 2.0 * std::numbers::pi / 16384.0;

static_assert(noexcept(diagnose_mismatch(std::declval<const MismatchEvidence&>(), std::declval<const DiagnosisLimits&>())));
static_assert(noexcept(std::declval<ChannelEvidence&>().sample(0.0, 0.0, 0, 0.0, 0.0)));
static_assert(noexcept(std::declval<JointSensorEstimator&>().update(std::declval<const hal::Feedback&>(), 0)));

// The sim board's knee: 1 deg tolerance, 250 deg/s x 1.5 at most, a 14-bit sensor.
DiagnosisLimits knee_limits() { return DiagnosisLimits{1.0 * kDeg, 1.5 * 250.0 * kDeg, kLsb}; }

MismatchEvidence gradual_step(double js_step_rad, double motor_step_rad) {
  MismatchEvidence e;
  e.have_step = true;
  e.joint_sensor_step_rad = js_step_rad;
  e.motor_step_rad = motor_step_rad;
  e.step_interval_s = 0.005;
  return e;
}

TEST(ChannelDiagnosis, MotorCountsThatStoodWhileTheJointSensorTravelledAreAFrozenEncoder) {
  MismatchEvidence e = gradual_step(0.5 * 0.005, 0.0);  // 0.5 rad/s, one 5 ms sample
  e.motor_still = true;
  e.joint_sensor_travel_rad = 1.1 * kDeg;
  EXPECT_EQ(diagnose_mismatch(e, knee_limits()), ChannelDiagnosis::kMotorEncoderFrozen);
  EXPECT_EQ(channel_named(ChannelDiagnosis::kMotorEncoderFrozen), PositionChannel::kMotorEncoder);
  // Less than half the tolerance of travel while the motor stood is within the backlash:
  // nothing to tell from.
  e.joint_sensor_travel_rad = 0.4 * kDeg;
  EXPECT_EQ(diagnose_mismatch(e, knee_limits()), ChannelDiagnosis::kAmbiguousBothMoved);
}

TEST(ChannelDiagnosis, AJointSensorThatStoodWhileTheMotorTravelledIsStuck) {
  MismatchEvidence e = gradual_step(0.0, -0.5 * 0.005);
  e.joint_sensor_still = true;
  e.motor_travel_rad = -1.1 * kDeg;
  EXPECT_EQ(diagnose_mismatch(e, knee_limits()), ChannelDiagnosis::kJointSensorStuck);
  EXPECT_EQ(channel_named(ChannelDiagnosis::kJointSensorStuck), PositionChannel::kJointSensor);
}

TEST(ChannelDiagnosis, AJointSensorStepBeyondAnyMotionIsItsJump) {
  // The joint can travel 375 deg/s x 5 ms = 1.875 deg in one sample interval; the bound adds
  // half the tolerance and two counts: 2.42 deg.
  const double bound_deg = 1.875 + 0.5 + 2.0 * kLsb / kDeg;
  MismatchEvidence e = gradual_step((bound_deg + 0.01) * kDeg, 0.0);
  e.motor_still = true;  // what a frozen encoder would also show: the step decides first
  e.joint_sensor_travel_rad = e.joint_sensor_step_rad;
  EXPECT_EQ(diagnose_mismatch(e, knee_limits()), ChannelDiagnosis::kJointSensorJump);
  e = gradual_step(-(bound_deg + 0.01) * kDeg, 0.0);
  EXPECT_EQ(diagnose_mismatch(e, knee_limits()), ChannelDiagnosis::kJointSensorJump);
}

TEST(ChannelDiagnosis, ChannelsThatPartWithinOneSampleAtAReachableSpeedAreAmbiguous) {
  // 1.5 deg in 5 ms with the motor standing: a sensor jump below the bound, or a frozen encoder
  // on a joint moving at 300 deg/s. Either is possible: the joint is cut.
  MismatchEvidence e = gradual_step(1.5 * kDeg, 0.0);
  e.motor_still = true;
  e.joint_sensor_travel_rad = 1.5 * kDeg;
  EXPECT_EQ(diagnose_mismatch(e, knee_limits()), ChannelDiagnosis::kAmbiguousFastSplit);
  EXPECT_EQ(channel_named(ChannelDiagnosis::kAmbiguousFastSplit), PositionChannel::kNone);
}

TEST(ChannelDiagnosis, BothChannelsMovingIsAmbiguous) {
  // A slipping gear or a miscounting encoder: both move, apart.
  MismatchEvidence e = gradual_step(0.5 * 0.005, 0.3 * 0.005);
  e.joint_sensor_travel_rad = 3.0 * kDeg;
  e.motor_travel_rad = 2.0 * kDeg;
  EXPECT_EQ(diagnose_mismatch(e, knee_limits()), ChannelDiagnosis::kAmbiguousBothMoved);
  EXPECT_EQ(channel_named(ChannelDiagnosis::kAmbiguousBothMoved), PositionChannel::kNone);
  EXPECT_EQ(stop_category(FaultCode::kJointSensorMismatch, PositionChannel::kNone), StopCategory::k0);
}

TEST(ChannelDiagnosis, TheEvidenceFollowsWhereEachChannelLastMoved) {
  ChannelEvidence ev;
  const double cpr = 1.0 / test::kCountsPerRad;  // one motor count, rad
  // Both move together at 0.5 rad/s for 10 samples, then the motor counts stand.
  double q = 0.2;
  std::int32_t counts = 1000;
  for (int k = 0; k < 10; ++k) {
    q += 0.5 * 0.005;
    counts += static_cast<std::int32_t>(std::lround(0.5 * 0.005 / cpr));
    ev.sample(q, kLsb, counts, counts * cpr, 0.005 * k);
    if (k == 0) continue;  // the first sample anchors both
    EXPECT_FALSE(ev.evidence().motor_still) << k;
    EXPECT_FALSE(ev.evidence().joint_sensor_still) << k;
  }
  const double q_freeze = q;
  for (int k = 10; k < 16; ++k) {
    q += 0.5 * 0.005;
    ev.sample(q, kLsb, counts + (k % 2), counts * cpr, 0.005 * k);  // a one-count dither
  }
  EXPECT_TRUE(ev.evidence().motor_still);
  EXPECT_FALSE(ev.evidence().joint_sensor_still);
  EXPECT_NEAR(ev.evidence().joint_sensor_travel_rad, q - q_freeze, 1e-12);
  EXPECT_NEAR(q - q_freeze, 6 * 0.5 * 0.005, 1e-12);
  EXPECT_NEAR(ev.evidence().joint_sensor_step_rad, 0.5 * 0.005, 1e-12);
  EXPECT_NEAR(ev.evidence().step_interval_s, 0.005, 1e-12);
}

// --- The supervisor against the synthetic world (the knee, sampled when cycle % 5 == 1) ---

JointSensorGeometry sensors() {
  JointSensorGeometry g;
  g.present = true;
  for (auto& j : g.joints) j.tolerance_rad = 1.0 * kDeg;
  g.lost_timeout_ns = 20'000'000;
  return g;
}

// The world with a motor encoder estimate that follows the counts (frozen counts freeze it),
// moving the knee at qd.
struct Rig {
  test::SyntheticWorld w;
  explicit Rig(double knee_qd = 0.0, const JointSensorGeometry& g = sensors()) : w(SafetyLimits{}, true, g) {
    w.estimate_is_truth = false;
    EXPECT_TRUE(w.configured);
    w.qd_rad_s << 0.0, knee_qd, 0.0;
  }
  // One cycle; the estimate is what the counts say (the world moves q first, then reports).
  SupervisorVerdict step() {
    for (Eigen::Index j = 0; j < 3; ++j) {
      const auto u = static_cast<std::size_t>(j);
      const double q_next = w.q_rad[j] + w.qd_rad_s[j] * test::kPeriod_s;
      const std::int32_t c = w.frozen[u] ? w.frozen_counts[u]
                                         : static_cast<std::int32_t>(std::lround(q_next * test::kCountsPerRad)) +
                                               w.count_offset[u];
      w.estimate.q_rad[j] = static_cast<double>(c) / test::kCountsPerRad;
      w.estimate.qd_rad_s[j] = w.frozen[u] ? 0.0 : w.qd_rad_s[j];
    }
    return w.step();
  }
  bool run() {
    for (int i = 0; i < 3; ++i) step();
    if (!w.sup.request_enable()) return false;
    for (int i = 0; i < 20 && w.sup.state() != SafetyState::kEnabled; ++i) step();
    step();
    return w.sup.request_run() && step().output_allowed;
  }
  // Steps until a new fault (the verdict that raised it), at most n cycles.
  std::optional<SupervisorVerdict> until_fault(int n) {
    for (int i = 0; i < n; ++i) {
      const SupervisorVerdict v = step();
      if (v.new_fault) return v;
    }
    return std::nullopt;
  }
  void finish_stop() {
    w.stop_finished = true;
    for (int i = 0; i < 1000 && w.sup.state() == SafetyState::kStopping; ++i) step();
  }
};

void expect_held_on(Rig& r, const SupervisorVerdict& v, FaultCode code, ChannelDiagnosis diag, PositionChannel failed) {
  const FaultRecord f = r.w.sup.first_fault();
  EXPECT_EQ(f.code, code) << fault_name(f.code);
  EXPECT_EQ(f.joint, 1);
  EXPECT_EQ(f.diagnosis, diag) << channel_diagnosis_name(f.diagnosis);
  EXPECT_EQ(f.category, StopCategory::k2);
  EXPECT_EQ(r.w.sup.failed_channel(1), failed);
  // The knee keeps its power; the whole reference stops from the measured state.
  EXPECT_TRUE(v.joint_enabled[1] && v.joint_enabled[0] && v.joint_enabled[2]);
  EXPECT_TRUE(v.begin_controlled_stop);
  EXPECT_TRUE(v.stop_from_measured);
  EXPECT_EQ(r.w.sup.cut_joints(), 0u);
  // The verdict that moves a joint onto its joint sensor passes no output (it was computed
  // from the failed encoder's reading); one that stays on the motor encoder does.
  EXPECT_EQ(v.output_allowed, failed != PositionChannel::kMotorEncoder);
  r.finish_stop();
  EXPECT_TRUE(r.w.sup.holding());
  EXPECT_EQ(r.w.sup.cut_joints(), 0u);
  // Holding: only that one fault on record, the failed channel's conditions raise nothing more.
  r.w.qd_rad_s.setZero();
  for (int i = 0; i < 100; ++i) r.step();
  EXPECT_EQ(r.w.sup.fault_count(), 1u) << fault_name(r.w.sup.faults()[r.w.sup.fault_count() - 1].code);
  EXPECT_TRUE(r.w.sup.holding());
  EXPECT_TRUE(r.w.verdict.joint_enabled[1]);
}

TEST(ChannelHold, AMotorEncoderJumpHoldsTheJointOnItsJointSensor) {
  Rig r(0.2);
  ASSERT_TRUE(r.run());
  for (int i = 0; i < 100; ++i) r.step();
  ASSERT_FALSE(r.w.sup.latched());
  r.w.count_offset[1] = static_cast<std::int32_t>(std::lround(10.0 * kDeg * test::kCountsPerRad));
  const auto v = r.until_fault(2);
  ASSERT_TRUE(v.has_value());
  expect_held_on(r, *v, FaultCode::kEncoderJump, ChannelDiagnosis::kMotorEncoderJump, PositionChannel::kMotorEncoder);
  // The mismatch with the jumped encoder stays present: it blocks reset, as before.
  EXPECT_FALSE(r.w.sup.reset());
}

TEST(ChannelHold, AFrozenMotorEncoderOnAMovingJointHoldsItOnItsJointSensor) {
  Rig r(0.5);
  ASSERT_TRUE(r.run());
  for (int i = 0; i < 50; ++i) r.step();
  r.w.freeze(1);
  // 1 deg at 0.5 rad/s: 35 ms, then the sample that shows it (<= 5 cycles).
  const auto v = r.until_fault(35 + 6);
  ASSERT_TRUE(v.has_value());
  expect_held_on(r, *v, FaultCode::kJointSensorMismatch, ChannelDiagnosis::kMotorEncoderFrozen,
                 PositionChannel::kMotorEncoder);
}

TEST(ChannelHold, AStuckJointSensorOnAMovingJointHoldsItOnItsMotorEncoder) {
  Rig r(-0.5);
  ASSERT_TRUE(r.run());
  for (int i = 0; i < 50; ++i) r.step();
  r.w.js_stuck[1] = true;
  const auto v = r.until_fault(35 + 6);
  ASSERT_TRUE(v.has_value());
  expect_held_on(r, *v, FaultCode::kJointSensorMismatch, ChannelDiagnosis::kJointSensorStuck,
                 PositionChannel::kJointSensor);
  // The joint sensor's own checks stay quiet from now on, lost included.
  r.w.js_not_ok[1] = true;
  for (int i = 0; i < 50; ++i) r.step();
  EXPECT_EQ(r.w.sup.fault_count(), 1u);
  EXPECT_TRUE(r.w.verdict.joint_enabled[1]);
}

TEST(ChannelHold, AJointSensorJumpHoldsTheJointOnItsMotorEncoder) {
  Rig r(0.0);  // at rest: the step, not motion, tells
  ASSERT_TRUE(r.run());
  for (int i = 0; i < 50; ++i) r.step();
  r.w.js_offset_rad[1] = 5.0 * kDeg;
  const auto v = r.until_fault(6);
  ASSERT_TRUE(v.has_value());
  expect_held_on(r, *v, FaultCode::kJointSensorMismatch, ChannelDiagnosis::kJointSensorJump,
                 PositionChannel::kJointSensor);
}

TEST(ChannelHold, ALostJointSensorHoldsTheJointOnItsMotorEncoder) {
  Rig r(0.2);
  ASSERT_TRUE(r.run());
  for (int i = 0; i < 50; ++i) r.step();
  r.w.js_not_ok[1] = true;
  const auto v = r.until_fault(6);
  ASSERT_TRUE(v.has_value());
  expect_held_on(r, *v, FaultCode::kJointSensorLost, ChannelDiagnosis::kJointSensorLost,
                 PositionChannel::kJointSensor);
}

TEST(ChannelHold, WhenTheDataCannotTellTheJointIsCut) {
  Rig r(0.0);
  ASSERT_TRUE(r.run());
  for (int i = 0; i < 50; ++i) r.step();
  // 1.5 deg in one sample at rest: a small sensor jump or a frozen encoder at speed.
  r.w.js_offset_rad[1] = 1.5 * kDeg;
  const auto v = r.until_fault(6);
  ASSERT_TRUE(v.has_value());
  const FaultRecord f = r.w.sup.first_fault();
  EXPECT_EQ(f.code, FaultCode::kJointSensorMismatch);
  EXPECT_EQ(f.diagnosis, ChannelDiagnosis::kAmbiguousFastSplit) << channel_diagnosis_name(f.diagnosis);
  EXPECT_EQ(f.category, StopCategory::k0);
  EXPECT_FALSE(v->joint_enabled[1]);
  EXPECT_TRUE(v->joint_enabled[0] && v->joint_enabled[2]);
  EXPECT_EQ(r.w.sup.failed_channel(1), PositionChannel::kNone);
}

TEST(ChannelHold, ASecondFailureOfTheHealthyChannelCutsTheJoint) {
  // Held on the motor encoder after a lost joint sensor; then the encoder jumps.
  Rig r(0.2);
  ASSERT_TRUE(r.run());
  for (int i = 0; i < 50; ++i) r.step();
  r.w.js_not_ok[1] = true;
  ASSERT_TRUE(r.until_fault(6).has_value());
  r.finish_stop();
  ASSERT_TRUE(r.w.sup.holding());
  r.w.count_offset[1] = static_cast<std::int32_t>(std::lround(10.0 * kDeg * test::kCountsPerRad));
  const auto v = r.until_fault(2);
  ASSERT_TRUE(v.has_value());
  // The jump first (the root cause); the jumped reading also leaves the hold window in the
  // same cycle (hold-motion, logged after it).
  ASSERT_GE(r.w.sup.fault_count(), 2u);
  const FaultRecord f = r.w.sup.faults()[1];
  EXPECT_EQ(f.code, FaultCode::kEncoderJump);
  EXPECT_EQ(f.category, StopCategory::k0);
  EXPECT_FALSE(v->joint_enabled[1]);
  EXPECT_TRUE(r.w.sup.holding()) << "hip and ankle hold on";

  // Held on the joint sensor after an encoder jump; then the sensor goes silent.
  Rig s(0.2);
  ASSERT_TRUE(s.run());
  for (int i = 0; i < 50; ++i) s.step();
  s.w.count_offset[1] = static_cast<std::int32_t>(std::lround(10.0 * kDeg * test::kCountsPerRad));
  ASSERT_TRUE(s.until_fault(2).has_value());
  ASSERT_EQ(s.w.sup.failed_channel(1), PositionChannel::kMotorEncoder);
  s.w.js_silent[1] = true;
  const auto u = s.until_fault(30);
  ASSERT_TRUE(u.has_value());
  const FaultRecord g = s.w.sup.faults()[s.w.sup.fault_count() - 1];
  EXPECT_EQ(g.code, FaultCode::kJointSensorLost);
  EXPECT_EQ(g.category, StopCategory::k0);
  EXPECT_EQ(g.diagnosis, ChannelDiagnosis::kOtherChannelInDoubt);
  EXPECT_FALSE(u->joint_enabled[1]);
}

TEST(ChannelHold, ABoardWithoutJointSensorsStillCutsAnEncoderJump) {
  Rig r(0.2, JointSensorGeometry{});
  ASSERT_TRUE(r.run());
  for (int i = 0; i < 50; ++i) r.step();
  r.w.count_offset[1] = static_cast<std::int32_t>(std::lround(10.0 * kDeg * test::kCountsPerRad));
  const auto v = r.until_fault(2);
  ASSERT_TRUE(v.has_value());
  const FaultRecord f = r.w.sup.first_fault();
  EXPECT_EQ(f.code, FaultCode::kEncoderJump);
  EXPECT_EQ(f.category, StopCategory::k0);
  EXPECT_EQ(f.diagnosis, ChannelDiagnosis::kNotApplicable);
  EXPECT_FALSE(v->joint_enabled[1]);
  EXPECT_EQ(r.w.sup.failed_channel(1), PositionChannel::kNone);
}

TEST(ChannelHold, TheJointSensorEstimateFollowsARampBetweenItsSamples) {
  // 0.5 rad/s, sampled every 5 ms: after the observer settles the angle between samples is
  // the extrapolation (no sample-and-hold step of 2.5 mrad), the velocity the ramp's.
  Rig r(0.5);
  for (int i = 0; i < 400; ++i) r.step();
  double worst_q = 0.0, worst_qd = 0.0;
  for (int i = 0; i < 50; ++i) {
    r.step();
    worst_q = std::fmax(worst_q, std::fabs(r.w.js_estimator.q_rad(1) - r.w.q_rad[1]));
    worst_qd = std::fmax(worst_qd, std::fabs(r.w.js_estimator.qd_rad_s(1) - 0.5));
  }
  EXPECT_LT(worst_q, 2.0 * kLsb);
  EXPECT_LT(worst_qd, 0.02);
}

TEST(ChannelHold, NoAllocationThroughTheDiagnosesAndHolds) {
  auto rigs = std::make_unique<Rig[]>(4);  // built before counting
  for (int k = 0; k < 4; ++k) rigs[static_cast<std::size_t>(k)].w.qd_rad_s << 0.0, 0.5, 0.0;
  rigs[0].w.estimate_is_truth = rigs[1].w.estimate_is_truth = rigs[2].w.estimate_is_truth =
      rigs[3].w.estimate_is_truth = false;
  auto counter = std::make_unique<llrr::test::CountAllocations>();
  for (int k = 0; k < 4; ++k) {
    Rig& r = rigs[static_cast<std::size_t>(k)];
    if (!r.run()) break;
    for (int i = 0; i < 50; ++i) r.step();
    if (k == 0) r.w.freeze(1);
    if (k == 1) r.w.js_stuck[1] = true;
    if (k == 2) r.w.js_offset_rad[1] = 5.0 * kDeg;
    if (k == 3) r.w.count_offset[1] = 1000;
    (void)r.until_fault(60);
    r.finish_stop();
    for (int i = 0; i < 100; ++i) r.step();
  }
  const std::uint64_t during = counter->count();
  counter.reset();
  for (int k = 0; k < 4; ++k) {
    const Rig& r = rigs[static_cast<std::size_t>(k)];
    EXPECT_TRUE(r.w.sup.holding()) << k;
    EXPECT_NE(r.w.sup.failed_channel(1), PositionChannel::kNone) << k << ": the scenario must really switch";
  }
  EXPECT_EQ(during, 0u);
}

}  // namespace
}  // namespace llrr::firmware
