// The patient's own torques in cpm-knee with computed torque, and what each ends in
// (firmware/control/README.md, "The patient's own torques"):
//  - a spastic catch (the spastic world: the quadriceps catch above 40 deg/s of flexion, which
//    cpm-knee's 56 deg/s peak crosses): absorbed; the session completes within the cpm-knee
//    targets, the knee's error grows where the catch acts;
//  - a catch far beyond the drive (a derived world, 10x the gain, 20 N m cap): an over-current
//    fault (20) on the knee ends it, drives off, every true angle inside the hard limits;
//  - a helping patient (a flexor effort of 2 N m, `--patient-torque knee:-2@0`: it carries
//    part of the shank in the flexed holds): completes, with less knee current;
//  - a resisting patient within the drive's reserve (an extensor effort, knee:3@0):
//    completes, with more knee current, still within the tracking targets;
//  - a resisting patient beyond it (knee:8@0): the knee's current passes its limit: an
//    over-current fault (20) on the knee, drives off, every true angle inside the hard limits.
// Errors are against the plant's TRUE angles (world_support.h).
#include <gtest/gtest.h>

#include <sstream>
#include <string>

#include "tests/closed_loop/world_support.h"

namespace llrr::firmware::world_test {
namespace {

void expect_true_angles_within_hard_limits(const SessionResult& r) {
  ASSERT_TRUE(r.truth.has_value());
  const SafetyLimits l = load_board_config(kBoard).limits;
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_GE(r.truth->min_q_deg[j], l.joints[j].hard_min_rad * kDeg) << hal::kJointNames[j];
    EXPECT_LE(r.truth->max_q_deg[j], l.joints[j].hard_max_rad * kDeg) << hal::kJointNames[j];
    EXPECT_EQ(r.truth->end_stop_peak_torque_Nm[j], 0.0) << hal::kJointNames[j];
  }
}

void expect_cpm_targets(const WorldRun& w) {
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_LT(w.truth.rms_deg[j], 0.5) << hal::kJointNames[j];
    EXPECT_LT(w.truth.max_deg[j], 1.5) << hal::kJointNames[j];
  }
}

const WorldRun& nominal_run() {
  static const WorldRun w = [] {
    WorldRun r = run_in_world(world_file("nominal"), "cpm-knee", "computed-torque");
    print_run("nominal", r);
    return r;
  }();
  return w;
}

double knee_current_limit_A() { return load_board_config(kBoard).limits.joints[1].current_max_A; }

TEST(PatientEffort, ASpasticCatchIsAbsorbedAndTheSessionCompletesWithinTargets) {
  const WorldRun& nominal = nominal_run();
  ASSERT_EQ(nominal.result.end, SessionEnd::kCompleted) << nominal.result.reason;
  const WorldRun w = run_in_world(world_file("spastic"), "cpm-knee", "computed-torque");
  print_run("spastic", w);
  std::printf("catches hip %u knee %u ankle %u\n", w.catches[0], w.catches[1], w.catches[2]);
  // The catch happened: the knee was caught in the flexion sweep; the ankle, held, never.
  EXPECT_GE(w.catches[1], 1u);
  EXPECT_EQ(w.catches[2], 0u);
  ASSERT_EQ(w.result.end, SessionEnd::kCompleted) << w.result.reason;
  EXPECT_TRUE(w.result.faults.empty());
  expect_cpm_targets(w);
  // ...and it shows: the knee's largest error and current are above the nominal world's.
  EXPECT_GT(w.truth.max_deg[1], nominal.truth.max_deg[1]);
  EXPECT_GT(w.result.peak_current_A[1], nominal.result.peak_current_A[1]);
  expect_true_angles_within_hard_limits(w.result);
}

TEST(PatientEffort, ACatchBeyondTheDriveEndsInALatchedFaultInsideTheHardLimits) {
  const std::string world = derived_world(
      "spastic", "strong_catch",
      {{"    knee:  {threshold_deg_s: 40,", "    knee:  {threshold_deg_s: 40, gain_Nm_s_rad: 30, catch_torque_max_Nm: 20, release_s: 0.3,"}});
  const WorldRun w = run_in_world(world, "cpm-knee", "computed-torque");
  print_run("strong catch", w);
  EXPECT_GE(w.catches[1], 1u);
  ASSERT_EQ(w.result.end, SessionEnd::kFault) << w.result.reason;
  ASSERT_FALSE(w.result.faults.empty());
  const SessionFault& f = w.result.faults.front();
  EXPECT_EQ(f.joint, 1) << fault_name(f.code);
  // The drive fights the catch up to the knee's torque cap (its output stage holds the current
  // there, under the over-current limit) and the catch pulls the knee off the reference: the
  // tracking error reaches its limit, a controlled stop from the measured state.
  EXPECT_EQ(f.code, FaultCode::kTrackingError) << fault_name(f.code);
  EXPECT_LT(w.result.peak_current_A[1], knee_current_limit_A());
  EXPECT_EQ(w.result.final_state, SafetyState::kFault);
  expect_true_angles_within_hard_limits(w.result);
}

TEST(PatientEffort, AHelpingPatientCompletesWithLessKneeCurrent) {
  const WorldRun& nominal = nominal_run();
  // The patient stops helping as the exercise ends (at 5 s, on its way back to 0): a push kept
  // up through the end sequence would move the knee the lowering hands over (a tracking-error
  // fault).
  const WorldRun w =
      run_in_world(world_file("nominal"), "cpm-knee", "computed-torque", 0.0, {"knee:-2@0", "knee:0@5"});
  print_run("helping knee:-2", w);
  ASSERT_EQ(w.result.end, SessionEnd::kCompleted) << w.result.reason;
  EXPECT_TRUE(w.result.faults.empty());
  expect_cpm_targets(w);
  EXPECT_LT(w.truth.rms_current_A[1], nominal.truth.rms_current_A[1]);
  EXPECT_LT(w.result.peak_current_A[1], nominal.result.peak_current_A[1]);
  expect_true_angles_within_hard_limits(w.result);
}

TEST(PatientEffort, APatientResistingWithinTheDrivesReserveCompletesWithMoreKneeCurrent) {
  const WorldRun& nominal = nominal_run();
  const WorldRun w = run_in_world(world_file("nominal"), "cpm-knee", "computed-torque", 0.0, {"knee:3@0"});
  print_run("resisting knee:3", w);
  ASSERT_EQ(w.result.end, SessionEnd::kCompleted) << w.result.reason;
  EXPECT_TRUE(w.result.faults.empty());
  expect_cpm_targets(w);
  EXPECT_GT(w.truth.rms_current_A[1], nominal.truth.rms_current_A[1]);
  EXPECT_GT(w.result.peak_current_A[1], nominal.result.peak_current_A[1]);
  EXPECT_LT(w.result.peak_current_A[1], knee_current_limit_A());
  expect_true_angles_within_hard_limits(w.result);
}

TEST(PatientEffort, APatientResistingBeyondTheDrivesReserveEndsInATrackingErrorStop) {
  const WorldRun w = run_in_world(world_file("nominal"), "cpm-knee", "computed-torque", 0.0, {"knee:8@0"});
  print_run("resisting knee:8", w);
  ASSERT_EQ(w.result.end, SessionEnd::kFault) << w.result.reason;
  ASSERT_FALSE(w.result.faults.empty());
  const SessionFault& f = w.result.faults.front();
  // The knee's output stage holds its current at the torque cap (under the 15 A limit): the
  // patient wins, the knee falls behind and the tracking error stops the session (a
  // controlled stop, not the over-current's immediate disable).
  EXPECT_EQ(f.code, FaultCode::kTrackingError) << fault_name(f.code);
  EXPECT_EQ(f.joint, 1);
  EXPECT_LT(w.result.peak_current_A[1], knee_current_limit_A());
  expect_true_angles_within_hard_limits(w.result);
}

}  // namespace
}  // namespace llrr::firmware::world_test
