// Fault codes (stable numbers, names, reactions, telemetry bits) and the fault log.
#include <gtest/gtest.h>

#include <cstring>
#include <set>
#include <string>

#include "firmware/safety/enable_refusal.h"
#include "firmware/safety/fault_codes.h"
#include "firmware/safety/supervisor.h"
#include "tests/safety/synthetic_world.h"

namespace llrr::firmware {
namespace {

TEST(FaultCodes, NumbersAreTheStableInterface) {
  // summary.json and telemetry carry these numbers: a change here breaks every reader.
  EXPECT_EQ(static_cast<int>(FaultCode::kSoftLimit), 10);
  EXPECT_EQ(static_cast<int>(FaultCode::kHardLimit), 11);
  EXPECT_EQ(static_cast<int>(FaultCode::kVelocityLimit), 12);
  EXPECT_EQ(static_cast<int>(FaultCode::kTrackingError), 13);
  EXPECT_EQ(static_cast<int>(FaultCode::kHardLimitPredicted), 14);
  EXPECT_EQ(static_cast<int>(FaultCode::kOverspeed), 15);
  EXPECT_EQ(static_cast<int>(FaultCode::kOvercurrent), 20);
  EXPECT_EQ(static_cast<int>(FaultCode::kEncoderJump), 21);
  EXPECT_EQ(static_cast<int>(FaultCode::kEncoderFrozen), 22);
  EXPECT_EQ(static_cast<int>(FaultCode::kStaleFeedback), 23);
  EXPECT_EQ(static_cast<int>(FaultCode::kJointSensorMismatch), 24);
  EXPECT_EQ(static_cast<int>(FaultCode::kJointSensorLost), 25);
  EXPECT_EQ(static_cast<int>(FaultCode::kWindingTemperature), 33);
  EXPECT_EQ(static_cast<int>(FaultCode::kDriveFault), 30);
  EXPECT_EQ(static_cast<int>(FaultCode::kDriveEnableTimeout), 31);
  EXPECT_EQ(static_cast<int>(FaultCode::kBusError), 32);
  EXPECT_EQ(static_cast<int>(FaultCode::kOverruns), 40);
  EXPECT_EQ(static_cast<int>(FaultCode::kNonFiniteOutput), 41);
  EXPECT_EQ(static_cast<int>(FaultCode::kEstop), 50);
  EXPECT_EQ(fault_bit(FaultCode::kEstop), 1u << 28);
  EXPECT_EQ(fault_bit(FaultCode::kSoftLimit), 1u << 0);
}

TEST(FaultCodes, NamesAndBitsAreUniqueAndEveryCodeHasThem) {
  std::set<std::string> names;
  std::uint32_t bits = 0;
  for (FaultCode c : kAllFaultCodes) {
    const char* n = fault_name(c);
    EXPECT_STRNE(n, "unknown");
    EXPECT_STRNE(n, "none");
    EXPECT_TRUE(names.insert(n).second) << n;
    const std::uint32_t b = fault_bit(c);
    EXPECT_EQ(b & (b - 1), 0u) << n << ": exactly one bit";
    EXPECT_NE(b, 0u) << n;
    EXPECT_EQ(bits & b, 0u) << n << ": bit reused";
    bits |= b;
  }
  EXPECT_STREQ(fault_name(FaultCode::kNone), "none");
  EXPECT_STREQ(fault_name(static_cast<FaultCode>(999)), "unknown");
  EXPECT_EQ(fault_bit(FaultCode::kNone), 0u);
}

TEST(FaultCodes, OnlyTrustedMotionFaultsGetAControlledStop) {
  for (FaultCode c : kAllFaultCodes) {
    // ...and the winding temperature, which trips with a margin below the winding's limit;
    // a predicted hard-limit crossing, where a cut is what would produce the breach; and a hold
    // overpowered from outside, where a cut would hand the joint to what overpowers it.
    const bool controlled = c == FaultCode::kSoftLimit || c == FaultCode::kVelocityLimit ||
                            c == FaultCode::kTrackingError || c == FaultCode::kWindingTemperature ||
                            c == FaultCode::kHardLimitPredicted || c == FaultCode::kHoldOverpowered;
    EXPECT_EQ(fault_reaction(c) == FaultReaction::kControlledStop, controlled) << fault_name(c);
  }
  EXPECT_EQ(fault_reaction(static_cast<FaultCode>(999)), FaultReaction::kImmediateDisable);
}

TEST(FaultLog, KeepsTheOldestRecordsAndCountsTheDropped) {
  FixedLog<FaultRecord, 4> log;
  for (int i = 0; i < 7; ++i) {
    const bool kept = log.push(FaultRecord{FaultCode::kEstop, -1, i, 0.0});
    EXPECT_EQ(kept, i < 4);
  }
  EXPECT_EQ(log.size(), 4u);
  EXPECT_EQ(log.dropped(), 3u);
  for (std::size_t i = 0; i < 4; ++i) EXPECT_EQ(log[i].t_ns, static_cast<hal::TimeNs>(i));
  log.clear();
  EXPECT_EQ(log.size(), 0u);
  EXPECT_EQ(log.dropped(), 0u);
}

TEST(FaultLog, SupervisorRecordsEachConditionOnceWithJointTimeAndValue) {
  test::SyntheticWorld w;
  ASSERT_TRUE(w.run());
  w.current_A = {0.0f, 0.0f, 12.0f};
  w.step();
  const hal::TimeNs t_fault = w.now_ns;
  w.steps(10);  // the current stays high: no second record
  ASSERT_EQ(w.sup.fault_count(), 1u);
  const FaultRecord r = w.sup.faults()[0];
  EXPECT_EQ(r.code, FaultCode::kOvercurrent);
  EXPECT_EQ(r.joint, 2);
  EXPECT_EQ(r.t_ns, t_fault);
  EXPECT_DOUBLE_EQ(r.value, 12.0);
  EXPECT_EQ(w.sup.fault_bits(), fault_bit(FaultCode::kOvercurrent));
  // Another condition while latched is recorded too (with its own joint), the first stays.
  w.estop = true;
  w.step();
  ASSERT_EQ(w.sup.fault_count(), 2u);
  EXPECT_EQ(w.sup.faults()[1].code, FaultCode::kEstop);
  EXPECT_EQ(w.sup.faults()[1].joint, -1);
  EXPECT_EQ(w.sup.first_fault().code, FaultCode::kOvercurrent);
  EXPECT_EQ(w.sup.fault_bits(), fault_bit(FaultCode::kOvercurrent) | fault_bit(FaultCode::kEstop));
}

TEST(FaultLog, RootCauseIsRecordedFirstWhenSeveralAppearTogether) {
  test::SyntheticWorld w;
  ASSERT_TRUE(w.run());
  // A glitch that also moves the estimate beyond the hard limit, in the same cycle.
  w.count_offset[0] = static_cast<std::int32_t>(1.5 * test::kCountsPerRad);
  w.estimate_is_truth = false;
  w.estimate.q_rad << 1.5, 0.0, 0.0;
  w.reference_is_truth = false;
  w.reference.q_rad = w.estimate.q_rad;
  w.step();
  EXPECT_EQ(w.sup.first_fault().code, FaultCode::kEncoderJump);
  EXPECT_GE(w.sup.fault_count(), 2u);
}

TEST(FaultLog, OverflowIsCountedAndNeverGrows) {
  test::SyntheticWorld w;
  w.step();
  // An e-stop toggling every cycle while disabled: one record per press.
  for (int i = 0; i < 200; ++i) {
    w.estop = (i % 2) == 0;
    w.step();
  }
  EXPECT_EQ(w.sup.fault_count(), Supervisor::kFaultLogCapacity);
  EXPECT_EQ(w.sup.dropped_fault_count(), 100u - Supervisor::kFaultLogCapacity);
  EXPECT_EQ(w.sup.faults()[0].code, FaultCode::kEstop);
}

TEST(EnableRefusal, DriveFaultBitsAreNamedAndUnknownOnesShownInHex) {
  EXPECT_EQ(drive_fault_names(0), "none");
  EXPECT_EQ(drive_fault_names(hal::drive_fault::kOvertemperature | hal::drive_fault::kEncoder),
            "overtemperature, encoder");
  EXPECT_EQ(drive_fault_names(static_cast<std::uint16_t>(hal::drive_fault::kInternal | 0x8000u)),
            "internal, unknown bits 0x8000");
}

TEST(EnableRefusal, EachCauseIsWordedWithItsJointValueAndLimit) {
  SafetyLimits l;
  l.joints[2].current_max_A = 10.0;
  EXPECT_EQ(describe_enable_block({EnableRefusal::kNone, FaultCode::kNone, -1, 0.0}, l), "");
  EXPECT_EQ(describe_enable_block({EnableRefusal::kCondition, FaultCode::kOvercurrent, 2, -12.5}, l),
            "over-current on the ankle: -12.5 A measured, limit 10 A (fault overcurrent, code 20)");
  EXPECT_EQ(describe_enable_block({EnableRefusal::kCondition, FaultCode::kStaleFeedback, 0, 0.25}, l),
            "the hip drive's feedback is stale: last sample 0.250 s old (fault stale-feedback, code 23)");
  EXPECT_EQ(describe_enable_block({EnableRefusal::kNoFeedback, FaultCode::kNone, 1, 0.0}, l),
            "no feedback from the knee drive");
  EXPECT_EQ(describe_enable_block({EnableRefusal::kLatched, FaultCode::kDriveFault, 1, 0.0}, l),
            "fault latched: the knee drive shows its fault status or dropped its enable (no fault bits) (fault "
            "drive-fault, code 30)");
}

}  // namespace
}  // namespace llrr::firmware
