// Stop categories and scope: the table (every code's category and scope, written out here
// independently of fault_codes.cpp), and the supervisor's per-joint verdicts: a joint-scope
// category-0 fault cuts that joint only while the others stop and hold; a category-2 stop
// ends holding every joint; a held joint that moves beyond the standstill window is cut
// (kHoldMotion); a robot-wide fault while holding cuts everything.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "firmware/safety/command_gate.h"
#include "firmware/safety/supervisor.h"
#include "tests/safety/synthetic_world.h"

namespace llrr::firmware {
namespace {

using test::kCountsPerRad;
using test::SyntheticWorld;

struct Row {
  StopCategory category;
  FaultScope scope;
};

TEST(StopCategories, EveryCodeHasTheDocumentedCategoryAndScope) {
  using C = FaultCode;
  constexpr StopCategory k0 = StopCategory::k0, k1 = StopCategory::k1, k2 = StopCategory::k2;
  constexpr FaultScope all = FaultScope::kAllJoints, joint = FaultScope::kFaultyJoint;
  const std::map<C, Row> table = {
      {C::kSoftLimit, {k2, joint}},          {C::kHardLimit, {k0, joint}},
      {C::kVelocityLimit, {k2, joint}},      {C::kTrackingError, {k2, joint}},
      {C::kHardLimitPredicted, {k2, joint}}, {C::kOverspeed, {k0, joint}},
      {C::kHoldMotion, {k0, joint}},         {C::kHoldOverpowered, {k2, joint}},
      {C::kOvercurrent, {k0, joint}},
      {C::kEncoderJump, {k0, joint}},        {C::kEncoderFrozen, {k0, joint}},
      {C::kStaleFeedback, {k0, joint}},      {C::kJointSensorMismatch, {k0, joint}},
      {C::kJointSensorLost, {k0, joint}},    {C::kDriveFault, {k0, joint}},
      {C::kDriveEnableTimeout, {k0, all}},   {C::kBusError, {k0, all}},
      {C::kWindingTemperature, {k1, joint}}, {C::kBusOff, {k0, all}},
      {C::kNoDriveOnBus, {k0, all}},         {C::kDriveNotDisabled, {k0, all}},
      {C::kOverruns, {k0, all}},
      {C::kNonFiniteOutput, {k0, all}},      {C::kEstop, {k0, all}},
  };
  ASSERT_EQ(table.size(), std::size(kAllFaultCodes));
  for (FaultCode c : kAllFaultCodes) {
    const auto it = table.find(c);
    ASSERT_NE(it, table.end()) << fault_name(c);
    EXPECT_EQ(stop_category(c), it->second.category) << fault_name(c);
    EXPECT_EQ(fault_scope(c), it->second.scope) << fault_name(c);
    EXPECT_EQ(fault_reaction(c) == FaultReaction::kImmediateDisable, it->second.category == k0) << fault_name(c);
  }
  // Unknown numbers: the safe default, everything off at once.
  EXPECT_EQ(stop_category(static_cast<FaultCode>(999)), k0);
  EXPECT_EQ(fault_scope(static_cast<FaultCode>(999)), all);
  EXPECT_EQ(static_cast<int>(FaultCode::kHoldMotion), 16);
  EXPECT_STREQ(fault_name(FaultCode::kHoldMotion), "hold-motion");
  EXPECT_EQ(static_cast<int>(FaultCode::kHoldOverpowered), 17);
  EXPECT_STREQ(fault_name(FaultCode::kHoldOverpowered), "hold-overpowered");
  EXPECT_EQ(fault_bit(FaultCode::kHoldOverpowered), 1u << 7);
}

// Steps until the controlled stop in progress is over (the synthetic reference never reports
// stop_finished, so at stop_time_s).
void finish_stop(SyntheticWorld& w) {
  for (int i = 0; i < 1000 && w.sup.state() == SafetyState::kStopping; ++i) w.step();
  ASSERT_NE(w.sup.state(), SafetyState::kStopping);
}

// The estimate says the knee is past soft_max (the drives giving `torque_Nm`): category 2, a
// stop, then a hold of all; true when the hold began.
bool hold_after_a_knee_soft_limit(SyntheticWorld& w, const Vec3& torque_Nm) {
  if (!w.run()) return false;
  w.estimate_is_truth = false;
  w.estimate.q_rad << 0.0, 1.01, 0.0;
  w.estimate.torque_Nm = torque_Nm;
  w.reference_is_truth = false;
  w.reference.q_rad = w.estimate.q_rad;
  if (w.step().fault != FaultCode::kSoftLimit) return false;
  finish_stop(w);
  return w.sup.holding();
}

TEST(StopCategories, AJointEncoderJumpCutsThatJointOnlyAndTheOthersStopThenHold) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.qd_rad_s << 0.3, 0.0, 0.5;
  w.steps(10);
  w.count_offset[2] = static_cast<std::int32_t>(std::lround(0.08 * kCountsPerRad));
  const SupervisorVerdict v = w.step();
  ASSERT_TRUE(v.new_fault);
  EXPECT_EQ(v.fault, FaultCode::kEncoderJump);
  EXPECT_EQ(v.fault_joint, 2);
  EXPECT_EQ(v.state, SafetyState::kStopping);
  EXPECT_TRUE(v.begin_controlled_stop) << "the others come to rest along a controlled stop";
  // The cutting verdict passes no output at all (it was computed from the jumped estimate),
  // the enable bits of the others held; from the next cycle their output passes again.
  EXPECT_FALSE(v.output_allowed);
  ControlOutput out;
  out.voltage_V << 5.0, 5.0, 5.0;
  const hal::Command cmd = make_command(v, out, 24.0);
  EXPECT_TRUE(cmd.joints[0].enable);
  EXPECT_TRUE(cmd.joints[1].enable);
  EXPECT_FALSE(cmd.joints[2].enable);
  for (const auto& jc : cmd.joints) EXPECT_EQ(jc.duty, 0.0f);
  const SupervisorVerdict next = w.step();
  EXPECT_TRUE(next.output_allowed);
  const hal::Command cmd2 = make_command(next, out, 24.0);
  EXPECT_NEAR(cmd2.joints[0].duty, 5.0f / 24.0f, 1e-6f);
  EXPECT_NEAR(cmd2.joints[1].duty, 5.0f / 24.0f, 1e-6f);
  EXPECT_EQ(cmd2.joints[2].duty, 0.0f);
  EXPECT_FALSE(cmd2.joints[2].enable);
  EXPECT_EQ(w.sup.cut_joints(), 0b100u);
  EXPECT_TRUE(w.sup.latched());

  // The stop brings hip and knee to rest; the ankle, unpowered, sinks on (no further fault
  // on it: it has no power left to react with, though its conditions are still tracked).
  w.qd_rad_s << 0.0, 0.0, -2.0;
  finish_stop(w);
  EXPECT_EQ(w.sup.state(), SafetyState::kFault);
  EXPECT_TRUE(w.sup.holding());
  EXPECT_NEAR(w.sup.hold_pose()[0], w.q_rad[0], 1e-3) << "held where the hold began";
  for (int i = 0; i < 500; ++i) {
    const SupervisorVerdict h = w.step();
    ASSERT_FALSE(h.new_fault) << i;
    ASSERT_TRUE(h.output_allowed);
    ASSERT_TRUE(h.joint_enabled[0] && h.joint_enabled[1]);
    ASSERT_FALSE(h.joint_enabled[2]);
  }
  EXPECT_LT(w.q_rad[2], w.limits.joints[2].hard_min_rad) << "the ankle did sink past its limits";
  EXPECT_EQ(w.sup.fault_count(), 1u);
  // The drives follow per joint: hip and knee enabled, the ankle not.
  EXPECT_TRUE(w.drive_enabled[0] && w.drive_enabled[1]);
  EXPECT_FALSE(w.drive_enabled[2]);
}

TEST(StopCategories, ACategoryTwoStopHoldsAndMotionBeyondTheWindowCutsThatJoint) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  // The estimate says the knee is past soft_max: category 2, a stop then a hold of all.
  w.estimate_is_truth = false;
  w.estimate.q_rad << 0.0, 1.01, 0.0;
  w.reference_is_truth = false;
  w.reference.q_rad = w.estimate.q_rad;
  const SupervisorVerdict v = w.step();
  ASSERT_EQ(v.fault, FaultCode::kSoftLimit);
  EXPECT_EQ(v.state, SafetyState::kStopping);
  finish_stop(w);
  ASSERT_TRUE(w.sup.holding());
  EXPECT_EQ(w.sup.cut_joints(), 0u);
  const double window = w.limits.standstill_window_rad;
  // Pushed (the estimate moves) to just inside the window: nothing.
  w.estimate.q_rad[0] = 0.99 * window;
  for (int i = 0; i < 50; ++i) ASSERT_FALSE(w.step().new_fault);
  // Beyond it, its own drive pushing it there: the hip is cut (category 0, its scope), the
  // knee and ankle go on holding.
  w.estimate.q_rad[0] = 1.01 * window;
  w.estimate.torque_Nm[0] = w.limits.hold_runaway_Nm;
  const SupervisorVerdict cut = w.step();
  ASSERT_TRUE(cut.new_fault);
  EXPECT_EQ(cut.fault, FaultCode::kHoldMotion);
  EXPECT_EQ(cut.fault_joint, 0);
  EXPECT_FALSE(cut.joint_enabled[0]);
  EXPECT_TRUE(cut.joint_enabled[1] && cut.joint_enabled[2]);
  EXPECT_EQ(cut.state, SafetyState::kFault);
  EXPECT_TRUE(w.sup.holding());
  EXPECT_NEAR(w.sup.faults()[w.sup.fault_count() - 1].value, 1.01 * window, 1e-12);
  // The other two driven out as well: nothing is left holding, every drive goes off.
  w.estimate.q_rad[1] = 1.01 + 2.0 * window;
  w.estimate.q_rad[2] = -2.0 * window;
  w.estimate.torque_Nm[1] = w.limits.hold_runaway_Nm;
  w.estimate.torque_Nm[2] = -w.limits.hold_runaway_Nm;
  const SupervisorVerdict off = w.step();
  EXPECT_TRUE(off.new_fault);
  EXPECT_FALSE(off.drives_enabled);
  EXPECT_FALSE(off.output_allowed);
  EXPECT_FALSE(w.sup.holding());
  EXPECT_EQ(w.sup.state(), SafetyState::kFault);
}

// Who moves a held joint decides: its drive pushing it the way it goes, by itself and beyond
// what holding takes, by hold_runaway_Nm or more, means the hold failed and it is cut;
// anything less (pushing back at a patient, giving all it has against gravity, giving up
// support to a leg lifted against gravity) is the hold overpowered from outside: it goes on,
// also past a limit.
TEST(StopCategories, AHoldOverpoweredFromOutsideGoesOnHoldingAndOneItsDriveMovesIsCut) {
  SyntheticWorld w;
  ASSERT_TRUE(hold_after_a_knee_soft_limit(w, Vec3::Zero()));
  const double window = w.limits.standstill_window_rad;
  const double runaway = w.limits.hold_runaway_Nm;
  // Out of the window towards +q with the hip's drive pushing +q by the runaway threshold
  // (the hold took 0 N m): its own drive moves it, hold-motion, cut.
  {
    SyntheticWorld driven = w;
    driven.estimate.q_rad[0] = 1.01 * window;
    driven.estimate.torque_Nm[0] = runaway;
    const SupervisorVerdict v = driven.step();
    ASSERT_TRUE(v.new_fault);
    EXPECT_EQ(v.fault, FaultCode::kHoldMotion);
    EXPECT_FALSE(v.joint_enabled[0]);
    EXPECT_TRUE(v.joint_enabled[1] && v.joint_enabled[2]);
  }
  // Pushing +q by just under it (jostled, a weak push along): overpowered, recorded, held.
  w.estimate.q_rad[0] = 1.01 * window;
  w.estimate.torque_Nm[0] = 0.99 * runaway;
  const SupervisorVerdict over = w.step();
  ASSERT_TRUE(over.new_fault);
  EXPECT_EQ(over.fault, FaultCode::kHoldOverpowered);
  EXPECT_EQ(over.fault_joint, 0);
  EXPECT_TRUE(over.joint_enabled[0] && over.joint_enabled[1] && over.joint_enabled[2]);
  EXPECT_TRUE(over.output_allowed);
  EXPECT_TRUE(w.sup.holding());
  // Pushed on past the hard limit, the drive pushing back: on record, still held.
  w.estimate.q_rad[0] = w.limits.joints[0].hard_max_rad + 0.01;
  w.estimate.torque_Nm[0] = -20.0;
  const SupervisorVerdict past = w.step();
  ASSERT_TRUE(past.new_fault);
  EXPECT_EQ(past.fault, FaultCode::kHardLimit);
  EXPECT_TRUE(past.joint_enabled[0]);
  // The drive turns to push the way the joint goes: the hold failed, the hip is cut, the
  // others hold on.
  w.estimate.torque_Nm[0] = runaway;
  const SupervisorVerdict cut = w.step();
  ASSERT_TRUE(cut.new_fault);
  EXPECT_EQ(cut.fault, FaultCode::kHoldMotion);
  EXPECT_FALSE(cut.joint_enabled[0]);
  EXPECT_TRUE(cut.joint_enabled[1] && cut.joint_enabled[2]);
  // Sinking under a load beyond the caps: the hold took 30 N m up (+q), the drive gives its
  // 27 N m up while the knee goes down: overpowered, held.
  SyntheticWorld sink;
  ASSERT_TRUE(hold_after_a_knee_soft_limit(sink, Vec3(0.0, 30.0, 0.0)));
  sink.estimate.q_rad[1] = 1.01 - 1.01 * window;
  sink.estimate.torque_Nm[1] = 27.0;
  const SupervisorVerdict sank = sink.step();
  ASSERT_TRUE(sank.new_fault);
  EXPECT_EQ(sank.fault, FaultCode::kHoldOverpowered);
  EXPECT_TRUE(sank.joint_enabled[1]);
}

TEST(StopCategories, ARobotWideFaultWhileHoldingCutsEverything) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.count_offset[1] = static_cast<std::int32_t>(std::lround(0.08 * kCountsPerRad));
  w.step();
  finish_stop(w);
  ASSERT_TRUE(w.sup.holding());
  w.estop = true;
  const SupervisorVerdict v = w.step();
  EXPECT_EQ(v.fault, FaultCode::kEstop);
  EXPECT_FALSE(v.drives_enabled);
  EXPECT_FALSE(w.sup.holding());
  EXPECT_EQ(w.sup.first_fault().code, FaultCode::kEncoderJump);
}

TEST(StopCategories, ARobotWideCategoryZeroFaultCutsEveryJointAtOnce) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.link_faults = hal::link_fault::kBusOff;
  const SupervisorVerdict v = w.step();
  EXPECT_EQ(v.fault, FaultCode::kBusOff);
  EXPECT_EQ(v.state, SafetyState::kFault);
  EXPECT_FALSE(v.drives_enabled);
  EXPECT_FALSE(v.begin_controlled_stop);
  EXPECT_FALSE(w.sup.holding());
}

TEST(StopCategories, PowerOffEndsAHoldAndResetFromAHoldTurnsEveryDriveOff) {
  {
    SyntheticWorld w;
    ASSERT_TRUE(w.run());
    w.count_offset[0] = static_cast<std::int32_t>(std::lround(0.08 * kCountsPerRad));
    w.step();
    finish_stop(w);
    ASSERT_TRUE(w.sup.holding());
    EXPECT_FALSE(w.sup.configure(w.limits, test::test_geometry())) << "no reconfiguration under power";
    EXPECT_TRUE(w.sup.request_power_off());
    EXPECT_FALSE(w.sup.holding());
    EXPECT_TRUE(w.sup.latched());
    EXPECT_FALSE(w.step().drives_enabled);
    EXPECT_TRUE(w.sup.reset());
  }
  {
    SyntheticWorld w;
    ASSERT_TRUE(w.run());
    w.count_offset[0] = static_cast<std::int32_t>(std::lround(0.08 * kCountsPerRad));
    w.step();
    finish_stop(w);
    ASSERT_TRUE(w.sup.holding());
    EXPECT_TRUE(w.sup.reset());
    EXPECT_EQ(w.sup.state(), SafetyState::kDisabled);
    EXPECT_EQ(w.sup.cut_joints(), 0u);
    const SupervisorVerdict v = w.step();
    EXPECT_FALSE(v.drives_enabled);
    EXPECT_FALSE(v.output_allowed);
    // Back to a normal start: enable and run again, every joint powered.
    EXPECT_TRUE(w.run());
    EXPECT_TRUE(w.verdict.joint_enabled[0] && w.verdict.joint_enabled[1] && w.verdict.joint_enabled[2]);
  }
}

TEST(StopCategories, ADriveThatStaysEnabledWhenCommandedOffIsAFaultForAsLongAsItLasts) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.drive_ignores_disable[1] = true;
  w.estop = true;
  ASSERT_EQ(w.step().fault, FaultCode::kEstop);
  const hal::TimeNs off_ns = w.now_ns;  // the enable bits went low in this verdict
  w.estop = false;
  // Within enable_timeout nothing more; the first cycle past it: fault 36 on the knee.
  int n = w.cycles_until_fault(1000);
  ASSERT_GT(n, 0);
  EXPECT_EQ(w.verdict.fault, FaultCode::kDriveNotDisabled);
  EXPECT_EQ(w.verdict.fault_joint, 1);
  EXPECT_EQ(w.now_ns, off_ns + w.limits.enable_timeout_ns + test::kPeriod_ns);
  EXPECT_EQ(stop_category(FaultCode::kDriveNotDisabled), StopCategory::k0);
  EXPECT_EQ(fault_scope(FaultCode::kDriveNotDisabled), FaultScope::kAllJoints);
  // Never forgotten: seconds later the condition is still checked, and refuses the reset.
  for (int i = 0; i < 3000; ++i) {
    const SupervisorVerdict v = w.step();
    ASSERT_FALSE(v.drives_enabled);
    ASSERT_FALSE(v.new_fault) << "recorded once while it lasts";
  }
  EXPECT_FALSE(w.sup.reset());
  EXPECT_EQ(w.sup.enable_block().why, EnableRefusal::kLatched);
  // The drive lets go: the condition clears, the reset is accepted.
  w.drive_ignores_disable[1] = false;
  w.drive_enabled[1] = false;
  w.step();
  EXPECT_TRUE(w.sup.reset());
}

TEST(StopCategories, ACutJointWhoseDriveStaysEnabledCutsEveryJoint) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.drive_ignores_disable[1] = true;
  w.count_offset[1] = static_cast<std::int32_t>(std::lround(0.08 * kCountsPerRad));
  ASSERT_EQ(w.step().fault, FaultCode::kEncoderJump);
  ASSERT_EQ(w.sup.cut_joints(), 0b010u);
  const int n = w.cycles_until_fault(1000);
  ASSERT_GT(n, 0);
  EXPECT_EQ(w.verdict.fault, FaultCode::kDriveNotDisabled);
  EXPECT_FALSE(w.verdict.drives_enabled) << "a drive that does not obey: nothing is held";
  EXPECT_FALSE(w.sup.holding());
}

TEST(StopCategories, AJointFaultBeforeTheDrivesAreOnIsAFaultOfEveryJoint) {
  SyntheticWorld w;
  w.step();
  w.current_A[1] = 50.0f;  // at rest: recorded, latched, nothing is powered
  const SupervisorVerdict v = w.step();
  EXPECT_EQ(v.fault, FaultCode::kOvercurrent);
  EXPECT_EQ(v.state, SafetyState::kFault);
  EXPECT_FALSE(v.drives_enabled);
  EXPECT_FALSE(w.sup.holding());
}

}  // namespace
}  // namespace llrr::firmware
