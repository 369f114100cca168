// The state machine: DISABLED -> (enable sequence) -> ENABLED -> RUNNING -> STOPPING ->
// ENABLED / DISABLED, FAULT latched until reset(); illegal requests refused and harmless.
#include <gtest/gtest.h>

#include "firmware/safety/supervisor.h"
#include "tests/safety/synthetic_world.h"

namespace llrr::firmware {
namespace {

using test::SyntheticWorld;

TEST(SupervisorStates, StartsDisabledAndRefusesEverythingButEnable) {
  SyntheticWorld w;
  ASSERT_TRUE(w.configured);
  EXPECT_EQ(w.sup.state(), SafetyState::kDisabled);
  const SupervisorVerdict v = w.step();
  EXPECT_FALSE(v.drives_enabled);
  EXPECT_FALSE(v.output_allowed);
  EXPECT_FALSE(w.sup.request_run());
  EXPECT_FALSE(w.sup.request_stop());
  EXPECT_FALSE(w.sup.reset());
  EXPECT_TRUE(w.sup.request_disable());  // already there: accepted, nothing happens
  EXPECT_EQ(w.sup.state(), SafetyState::kDisabled);
  EXPECT_EQ(w.sup.counters().refused_requests, 3u);
}

TEST(SupervisorStates, EnableIsRefusedUnconfiguredBeforeFeedbackAndOutsideSoftLimits) {
  Supervisor unconfigured;
  EXPECT_FALSE(unconfigured.request_enable());

  SyntheticWorld w;
  EXPECT_FALSE(w.sup.request_enable()) << "no feedback seen yet";
  w.q_rad << 0.0, 1.05, 0.0;  // beyond the knee's soft_max of 1.0
  w.step();
  EXPECT_FALSE(w.sup.request_enable());
  w.q_rad.setZero();
  w.estop = true;
  w.step();  // e-stop while disabled latches a fault
  EXPECT_EQ(w.sup.state(), SafetyState::kFault);
  EXPECT_FALSE(w.sup.request_enable());
}

TEST(SupervisorStates, EnableSequenceWaitsForEveryDriveThenHolds) {
  SyntheticWorld w;
  w.step();
  ASSERT_TRUE(w.sup.request_enable());
  EXPECT_FALSE(w.sup.request_enable()) << "already enabling";
  SupervisorVerdict v = w.step();
  EXPECT_EQ(v.state, SafetyState::kDisabled);
  EXPECT_TRUE(v.drives_enabled) << "enable bits go out while the drives come up";
  EXPECT_FALSE(v.output_allowed) << "no duty before every drive reports enabled";
  EXPECT_NE(w.sup.advisories() & advisory::kEnabling, 0u);
  v = w.step();  // drives report kEnabled now
  EXPECT_EQ(v.state, SafetyState::kEnabled);
  EXPECT_FALSE(v.output_allowed) << "the first ENABLED cycle was checked as DISABLED";
  v = w.step();
  EXPECT_TRUE(v.output_allowed);
  EXPECT_TRUE(v.drives_enabled);
}

TEST(SupervisorStates, EnableSequenceCanBeAbandoned) {
  SyntheticWorld w;
  w.drive_refuses_enable[1] = true;
  w.step();
  ASSERT_TRUE(w.sup.request_enable());
  w.steps(10);
  EXPECT_TRUE(w.sup.request_disable());
  EXPECT_FALSE(w.step().drives_enabled);
  w.steps(500);  // past the enable timeout: abandoned, so no timeout fault
  EXPECT_EQ(w.sup.state(), SafetyState::kDisabled);
  EXPECT_EQ(w.sup.fault_count(), 0u);
}

TEST(SupervisorStates, RunStopReturnsToHoldingWhenTheStopHasFinished) {
  SyntheticWorld w;
  ASSERT_TRUE(w.enable());
  EXPECT_FALSE(w.sup.request_stop()) << "nothing to stop while holding";
  ASSERT_TRUE(w.sup.request_run());
  EXPECT_EQ(w.sup.state(), SafetyState::kRunning);
  EXPECT_FALSE(w.sup.request_run());
  w.steps(5);
  ASSERT_TRUE(w.sup.request_stop());
  EXPECT_TRUE(w.sup.request_stop()) << "idempotent while stopping";
  SupervisorVerdict v = w.step();
  EXPECT_EQ(v.state, SafetyState::kStopping);
  EXPECT_TRUE(v.begin_controlled_stop);
  EXPECT_TRUE(v.output_allowed);
  v = w.step();
  EXPECT_FALSE(v.begin_controlled_stop);
  EXPECT_FALSE(w.sup.request_run()) << "no run while stopping";
  w.stop_finished = true;
  v = w.step();
  EXPECT_EQ(v.state, SafetyState::kEnabled);
  EXPECT_TRUE(v.drives_enabled);
  EXPECT_EQ(w.sup.fault_count(), 0u);
}

TEST(SupervisorStates, StopEndsAtTheDeadlineEvenIfTheReferenceNeverSettles) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  ASSERT_TRUE(w.sup.request_stop());
  const int stop_cycles = static_cast<int>(std::lround(w.limits.stop_time_s / test::kPeriod_s));
  w.step();  // begins the stop
  for (int i = 1; i < stop_cycles; ++i) ASSERT_EQ(w.step().state, SafetyState::kStopping) << i;
  EXPECT_EQ(w.step().state, SafetyState::kEnabled);
}

TEST(SupervisorStates, DisableWhileRunningGoesThroughAControlledStop) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  ASSERT_TRUE(w.sup.request_disable());
  SupervisorVerdict v = w.step();
  EXPECT_EQ(v.state, SafetyState::kStopping);
  EXPECT_TRUE(v.begin_controlled_stop);
  EXPECT_TRUE(v.drives_enabled);
  w.stop_finished = true;
  v = w.step();
  EXPECT_EQ(v.state, SafetyState::kDisabled);
  EXPECT_FALSE(v.drives_enabled);
  EXPECT_FALSE(v.output_allowed);
  EXPECT_FALSE(w.sup.latched());
}

TEST(SupervisorStates, DisableWhileHoldingIsImmediate) {
  SyntheticWorld w;
  ASSERT_TRUE(w.enable());
  ASSERT_TRUE(w.sup.request_disable());
  EXPECT_EQ(w.sup.state(), SafetyState::kDisabled);
  EXPECT_FALSE(w.step().drives_enabled);
}

TEST(SupervisorStates, AFaultDuringAnOperatorStopMakesItEndInFault) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  ASSERT_TRUE(w.sup.request_stop());
  w.step();
  w.qd_rad_s << 3.2, 0.0, 0.0;  // velocity limit: controlled stop, already stopping
  SupervisorVerdict v = w.step();
  EXPECT_TRUE(v.new_fault);
  EXPECT_EQ(v.state, SafetyState::kStopping);
  EXPECT_FALSE(v.begin_controlled_stop) << "the stop in progress goes on";
  w.qd_rad_s.setZero();
  w.stop_finished = true;
  EXPECT_EQ(w.step().state, SafetyState::kFault);
}

TEST(SupervisorStates, FaultRefusesCommandsUntilResetThenStartsOver) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.estop = true;
  w.step();
  w.estop = false;
  w.step();
  ASSERT_EQ(w.sup.state(), SafetyState::kFault);
  EXPECT_FALSE(w.sup.request_enable());
  EXPECT_FALSE(w.sup.request_run());
  EXPECT_FALSE(w.sup.request_stop());
  EXPECT_TRUE(w.sup.request_disable()) << "already disabled";
  EXPECT_EQ(w.sup.state(), SafetyState::kFault);
  EXPECT_NE(w.sup.fault_bits(), 0u);
  ASSERT_TRUE(w.sup.reset());
  EXPECT_FALSE(w.sup.reset()) << "only from FAULT";
  EXPECT_EQ(w.sup.fault_bits(), 0u);
  EXPECT_EQ(w.sup.first_fault().code, FaultCode::kNone);
  EXPECT_EQ(w.sup.fault_count(), 1u) << "the log is a record: it survives the reset";
  EXPECT_TRUE(w.run());
}

TEST(SupervisorStates, ResetIsRefusedWhileAControlledStopIsStillRunning) {
  SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.qd_rad_s << 3.2, 0.0, 0.0;
  w.step();
  w.qd_rad_s.setZero();
  ASSERT_EQ(w.sup.state(), SafetyState::kStopping);
  ASSERT_TRUE(w.sup.latched());
  EXPECT_FALSE(w.sup.reset());
  EXPECT_FALSE(w.sup.request_run());
}

TEST(SupervisorStates, ConfigureOnlyWhenIdleAndOnlyConsistentLimits) {
  SyntheticWorld w;
  SafetyLimits bad = w.limits;
  bad.joints[1].soft_max_rad = 1.3;  // beyond hard_max
  EXPECT_FALSE(w.sup.configure(bad, test::test_geometry()));
  bad = w.limits;
  bad.joints[0].current_max_A = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(w.sup.configure(bad, test::test_geometry()));
  JointGeometry g = test::test_geometry();
  g.counts_per_joint_rad[2] = 0.0;
  EXPECT_FALSE(w.sup.configure(w.limits, g));
  ASSERT_TRUE(w.run());
  EXPECT_FALSE(w.sup.configure(w.limits, test::test_geometry())) << "never while running";
}

TEST(SupervisorStates, StateNamesAreDistinct) {
  EXPECT_STREQ(safety_state_name(SafetyState::kDisabled), "disabled");
  EXPECT_STREQ(safety_state_name(SafetyState::kEnabled), "enabled");
  EXPECT_STREQ(safety_state_name(SafetyState::kRunning), "running");
  EXPECT_STREQ(safety_state_name(SafetyState::kStopping), "stopping");
  EXPECT_STREQ(safety_state_name(SafetyState::kFault), "fault");
  EXPECT_STREQ(safety_state_name(static_cast<SafetyState>(99)), "unknown");
}

TEST(SupervisorStates, EnableBlockNamesEachCauseOfARefusal) {
  Supervisor unconfigured;
  EXPECT_EQ(unconfigured.enable_block().why, EnableRefusal::kNotConfigured);

  SyntheticWorld w;
  EXPECT_EQ(w.sup.enable_block().why, EnableRefusal::kNoFeedback);
  EXPECT_EQ(w.sup.enable_block().joint, 0);
  w.dropped[2] = true;  // the ankle drive never answers
  w.step();
  EXPECT_EQ(w.sup.enable_block().why, EnableRefusal::kNoFeedback);
  EXPECT_EQ(w.sup.enable_block().joint, 2);
  w.dropped[2] = false;
  w.q_rad << 0.0, 1.05, 0.0;  // beyond the knee's soft_max of 1.0
  w.step();
  EnableBlock b = w.sup.enable_block();
  EXPECT_EQ(b.why, EnableRefusal::kOutsideSoftLimits);
  EXPECT_EQ(b.joint, 1);
  EXPECT_DOUBLE_EQ(b.value, 1.05);
  w.q_rad << 0.0, 0.0, 1.25;  // beyond the ankle's hard limit: a reset-blocking condition first
  w.step();
  b = w.sup.enable_block();
  EXPECT_EQ(b.why, EnableRefusal::kCondition);
  EXPECT_EQ(b.code, FaultCode::kHardLimit);
  EXPECT_EQ(b.joint, 2);
  EXPECT_FALSE(w.sup.latched()) << "a limit crossed while disabled is not raised";
  w.q_rad.setZero();
  w.step();
  EXPECT_EQ(w.sup.enable_block().why, EnableRefusal::kNone);
  ASSERT_TRUE(w.sup.request_enable());
  EXPECT_EQ(w.sup.enable_block().why, EnableRefusal::kBusy);
}

TEST(SupervisorStates, DriveFaultWhileDisabledIsRecordedLatchesAndRefusesTheEnable) {
  SyntheticWorld w;
  w.drive_faults[1] = hal::drive_fault::kUndervoltage;
  const SupervisorVerdict v = w.step();
  EXPECT_TRUE(v.new_fault);
  EXPECT_EQ(v.fault, FaultCode::kDriveFault);
  EXPECT_EQ(v.state, SafetyState::kFault);
  EXPECT_FALSE(v.drives_enabled);
  ASSERT_EQ(w.sup.fault_count(), 1u);
  EXPECT_EQ(w.sup.faults()[0].joint, 1);
  EXPECT_EQ(w.sup.faults()[0].value, static_cast<double>(hal::drive_fault::kUndervoltage));
  EXPECT_FALSE(w.sup.request_enable());
  const EnableBlock b = w.sup.enable_block();
  EXPECT_EQ(b.why, EnableRefusal::kLatched);
  EXPECT_EQ(b.code, FaultCode::kDriveFault);
  EXPECT_EQ(b.joint, 1);
  // Reset acknowledges the bits the drive still shows: not raised again, and the enable's
  // rising edge clears them in the drive.
  ASSERT_TRUE(w.sup.reset());
  w.steps(5);
  EXPECT_EQ(w.sup.state(), SafetyState::kDisabled);
  EXPECT_EQ(w.sup.fault_count(), 1u);
  EXPECT_TRUE(w.enable());
  EXPECT_EQ(w.drive_faults[1], 0);
  // A fault that comes back after that is a new one.
  w.sup.request_disable();
  w.steps(3);
  w.drive_faults[1] = hal::drive_fault::kOvertemperature;
  EXPECT_TRUE(w.step().new_fault);
  EXPECT_EQ(w.sup.fault_count(), 2u);
}

TEST(SupervisorStates, OvercurrentReadingWhileDisabledIsRecordedAndLatches) {
  SyntheticWorld w;
  w.current_A[0] = 12.0f;
  const SupervisorVerdict v = w.step();
  EXPECT_EQ(v.fault, FaultCode::kOvercurrent);
  EXPECT_EQ(v.state, SafetyState::kFault);
  ASSERT_EQ(w.sup.fault_count(), 1u);
  EXPECT_EQ(w.sup.faults()[0].joint, 0);
  EXPECT_DOUBLE_EQ(w.sup.faults()[0].value, 12.0);
  EXPECT_FALSE(w.sup.reset()) << "reset-blocking while the reading stays";
  w.current_A[0] = 0.0f;
  w.step();
  EXPECT_TRUE(w.sup.reset());
  EXPECT_TRUE(w.enable());
}

}  // namespace
}  // namespace llrr::firmware
