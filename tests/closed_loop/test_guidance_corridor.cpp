// Assist as needed: the tracking-error limit follows the impedance controller's guidance
// (firmware/safety/README.md, fault 13). Sessions of cpm-knee on the sim board (nominal world,
// the reference patient) with a patient's push on the knee (--patient-torque) from 1 s until
// 5 s, before the session's end makes the robot lead again. The expectations are the
// documented formula with the board's values, not figures read off a run:
//   limit(g) = e + (1 - g) (c - e),  e = tracking_error_max_deg 5, c = tracking_corridor_deg 30
// so 15 deg at 60 % guidance and 30 deg at 0 %. The deviation is measured against the plant's
// TRUE angle (world_support.h's probe). Each fault's value is the error in the cycle that
// trips: past the limit by at most one cycle's motion (velocity_max 250 deg/s x 1 ms).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "firmware/app/session.h"
#include "tests/closed_loop/world_support.h"

namespace llrr::firmware {
namespace {

using world_test::kDeg;

constexpr double kE_deg = 5.0;    // boards/sim/board.yaml limits.knee.tracking_error_max_deg
constexpr double kC_deg = 30.0;   // limits.knee.tracking_corridor_deg
constexpr double kOneCycle_deg = 250.0 * 1e-3;
constexpr std::size_t kKnee = 1;

double corridor_deg(double guidance) { return kE_deg + (1.0 - guidance) * (kC_deg - kE_deg); }

struct CorridorRun {
  SessionResult result;
  double max_true_knee_deviation_deg = 0.0;  // RUNNING and STOPPING cycles
};

// The push: model sign, negative = knee flexion, the way cpm-knee goes; 8 N m takes the knee
// 8 / (g x 100 N m/rad) off the reference at rest (the board's knee stiffness at guidance g):
// 4.6 deg at full guidance (plus the lag of a moving reference), 7.6 deg at 60 %.
CorridorRun run(const std::string& controller, std::optional<double> guidance_percent, double push_Nm) {
  world_test::TruthProbe probe;
  SessionOptions o = world_test::world_options(world_test::world_file("nominal"), "cpm-knee");
  o.controller = controller;
  o.guidance_percent = guidance_percent;
  o.probe = &probe;
  if (push_Nm != 0.0) {
    o.patient_torques.push_back(parse_patient_torque("knee:" + std::to_string(-push_Nm) + "@1.0"));
    o.patient_torques.push_back(parse_patient_torque("knee:0@5.0"));
  }
  CorridorRun r;
  o.edit_board = [edit = o.edit_board](BoardConfig& b) {
    edit(b);
    EXPECT_NEAR(b.limits.joints[kKnee].tracking_error_max_rad * kDeg, kE_deg, 1e-9);
    EXPECT_NEAR(b.limits.joints[kKnee].tracking_corridor_rad * kDeg, kC_deg, 1e-9);
  };
  r.result = run_session(o);
  r.max_true_knee_deviation_deg = world_test::true_tracking(r.result, probe).max_deg[kKnee];
  std::printf("[figures] %s guidance %.0f %% push %.0f N m: %s, max true knee deviation %.2f deg", controller.c_str(),
              guidance_percent.value_or(100.0), push_Nm,
              session_end_name(r.result.end), r.max_true_knee_deviation_deg);
  for (const SessionFault& f : r.result.faults) {
    std::printf(", fault %s joint %d at %.3f s value %.3f deg", fault_name(f.code), f.joint, f.t_s, f.value * kDeg);
  }
  std::printf("\n");
  return r;
}

void expect_tracking_fault_at(const CorridorRun& r, int joint, double limit_deg) {
  ASSERT_EQ(r.result.end, SessionEnd::kFault) << r.result.reason;
  ASSERT_FALSE(r.result.faults.empty());
  const SessionFault& f = r.result.faults.front();
  EXPECT_EQ(f.code, FaultCode::kTrackingError) << fault_name(f.code);
  if (joint >= 0) {
    EXPECT_EQ(f.joint, joint);
  }
  EXPECT_GT(std::fabs(f.value) * kDeg, limit_deg);
  EXPECT_LE(std::fabs(f.value) * kDeg, limit_deg + kOneCycle_deg);
}

TEST(GuidanceCorridor, TheFormulasFiguresAreTheDocumentedOnes) {
  EXPECT_DOUBLE_EQ(corridor_deg(1.0), 5.0);
  EXPECT_DOUBLE_EQ(corridor_deg(0.6), 15.0);
  EXPECT_DOUBLE_EQ(corridor_deg(0.0), 30.0);
}

// At 60 % guidance the patient leads the knee 8 N m ahead: more than 5 deg off the reference
// (where the unwidened check stopped it) and inside the 15 deg corridor: the session completes.
TEST(GuidanceCorridor, AtLowGuidanceAPatientLeadingOffTheReferenceCompletesWithinTheCorridor) {
  const CorridorRun r = run("impedance", 60.0, 8.0);
  EXPECT_EQ(r.result.end, SessionEnd::kCompleted) << r.result.reason;
  EXPECT_TRUE(r.result.faults.empty());
  EXPECT_GT(r.max_true_knee_deviation_deg, kE_deg + 2.0) << "the push must take the knee past full guidance's limit";
  EXPECT_LT(r.max_true_knee_deviation_deg, corridor_deg(0.6));
}

// The same push at full guidance: the limit is tracking_error_max, and the push beats it.
TEST(GuidanceCorridor, TheSamePushAtFullGuidanceIsATrackingError) {
  expect_tracking_fault_at(run("impedance", 100.0, 8.0), static_cast<int>(kKnee), kE_deg);
}

// PID has no guidance: nothing widens. The push (through the leg's coupling) trips the
// unwidened 5 deg limit (on the hip: the PID holds the knee itself within 2 deg).
TEST(GuidanceCorridor, WithPidTheSamePushStillTripsTheUnwidenedLimit) {
  expect_tracking_fault_at(run("pid", std::nullopt, 8.0), -1, kE_deg);
}

// Twice the push at 60 %: 15 deg off at rest, beyond the corridor; stopped at its edge.
TEST(GuidanceCorridor, BeyondTheCorridorAtLowGuidanceIsATrackingError) {
  expect_tracking_fault_at(run("impedance", 60.0, 16.0), static_cast<int>(kKnee), corridor_deg(0.6));
}

// At 0 % the robot is transparent and a leg that makes no effort stays behind the reference:
// stopped where it leaves the corridor's 30 deg, not at 5 deg.
TEST(GuidanceCorridor, AtZeroGuidanceALegThatDoesNotFollowIsStoppedAtTheCorridor) {
  expect_tracking_fault_at(run("impedance", 0.0, 0.0), static_cast<int>(kKnee), corridor_deg(0.0));
}

}  // namespace
}  // namespace llrr::firmware
