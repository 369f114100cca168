// Acceptance figures of the README's tracking table, on the sim boards with the paper's
// parameters. The expectations are the documented targets, not figures read off a run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "firmware/app/session.h"
#include "firmware/config/board_config.h"

namespace llrr::firmware {
namespace {

const std::string kBoard = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";
const std::string kSupine = std::string(LLRR_SOURCE_DIR) + "/boards/sim/supine.yaml";

// The built-in gait at the amplitude the paper's drives carry with the reference patient's leg.
const std::string kGait70 = std::string(LLRR_SOURCE_DIR) + "/boards/sim/exercises/gait-70.yaml";

SessionResult run(const std::string& board, const std::string& exercise, const std::string& controller,
                  double duration_s = 0.0) {
  SessionOptions o;
  o.board_path = board;
  o.exercise = exercise;
  o.controller = controller;
  o.duration_s = duration_s;
  SessionResult r = run_session(o);
  std::printf("%s %s on %s: %s %s; rms deg %.3f %.3f %.3f; max deg %.3f %.3f %.3f; peak A %.2f %.2f %.2f\n",
              exercise.c_str(), controller.c_str(), r.board.c_str(), session_end_name(r.end), r.reason.c_str(),
              r.rms_error_deg[0], r.rms_error_deg[1], r.rms_error_deg[2], r.max_error_deg[0], r.max_error_deg[1],
              r.max_error_deg[2], r.peak_current_A[0], r.peak_current_A[1], r.peak_current_A[2]);
  for (std::size_t j = 0; j < 3; ++j) {
    const std::string n = std::string(hal::kJointNames[j]);
    ::testing::Test::RecordProperty(n + "_rms_error_deg", std::to_string(r.rms_error_deg[j]));
    ::testing::Test::RecordProperty(n + "_max_error_deg", std::to_string(r.max_error_deg[j]));
  }
  return r;
}

// The error statistics of the session, recomputed from the telemetry records independently
// of the cycle's own accumulators.
void expect_telemetry_agrees(const SessionResult& r) {
  ASSERT_EQ(r.telemetry.size(), r.cycles);
  EXPECT_EQ(r.telemetry_dropped, 0u);
  std::array<double, 3> sum{}, mx{};
  std::size_t n = 0;
  for (const TelemetryRecord& t : r.telemetry) {
    const auto s = static_cast<SafetyState>(t.state);
    if (s != SafetyState::kRunning && s != SafetyState::kStopping) continue;
    ++n;
    for (std::size_t j = 0; j < 3; ++j) {
      const double e = (t.q_ref_rad[j] - t.q_rad[j]) * 180.0 / std::numbers::pi;
      sum[j] += e * e;
      mx[j] = std::max(mx[j], std::fabs(e));
    }
  }
  ASSERT_EQ(n, r.tracking_samples);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(std::sqrt(sum[j] / static_cast<double>(n)), r.rms_error_deg[j], 1e-6);
    EXPECT_NEAR(mx[j], r.max_error_deg[j], 1e-6);
  }
}

TEST(Acceptance, CpmKneeComputedTorqueTracksWithinHalfADegreeRms) {
  const SessionResult r = run(kBoard, "cpm-knee", "computed-torque");
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
  EXPECT_EQ(r.final_state, SafetyState::kDisabled);
  EXPECT_TRUE(r.faults.empty());
  // The exercise ran: 0 -> 60 deg -> 0 at 30 deg/s is 4 s of sweeps plus holds.
  EXPECT_GT(static_cast<double>(r.tracking_samples), 4.0 * r.rate_hz);
  // The knee reached the exercise's 60 deg of flexion (model angle -60 deg in every posture).
  EXPECT_NEAR(r.max_abs_angle_deg[1], 60.0, 1.0);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_LT(r.rms_error_deg[j], 0.5) << hal::kJointNames[j];
    EXPECT_LT(r.max_error_deg[j], 1.5) << hal::kJointNames[j];
  }
  expect_telemetry_agrees(r);
}

TEST(Acceptance, GaitComputedTorqueTracksWithinOneDegreeRms) {
  const SessionResult r = run(kBoard, kGait70, "computed-torque");
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
  // 10 cycles of 2 s plus one fade-in and one fade-out period.
  EXPECT_GT(static_cast<double>(r.tracking_samples), 20.0 * r.rate_hz);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_LT(r.rms_error_deg[j], 1.0) << hal::kJointNames[j];
  expect_telemetry_agrees(r);
}

// The supine variant, for the record. The hip holds the robot's straight horizontal leg with
// 28.7 N m (18.9 A of the drive's 20 A stall current): beyond its 27.4 N m torque cap and the
// 90 % of its 19.5 A current limit (which must sit below the stall current to trip at all),
// so even a session cut to 3 s is refused before anything moves (test_feasibility).
TEST(Acceptance, CpmKneeComputedTorqueSupineIsRefusedAtTheHip) {
  const SessionResult r = run(kSupine, "cpm-knee", "computed-torque", 3.0);
  ASSERT_EQ(r.end, SessionEnd::kRefused) << r.reason;
  EXPECT_NE(r.reason.find("beyond the hip drive in the supine posture: it needs 28.70 N m, above its torque cap"), std::string::npos) << r.reason;
  EXPECT_EQ(r.tracking_samples, 0u);
}

// The PID-only figures, for the report. The supine board refuses it as it refuses every
// controller (the check is the model's, not the controller's): the hip cannot hold the leg.
TEST(Acceptance, PidFiguresForTheRecord) {
  const SessionResult supine = run(kSupine, "cpm-knee", "pid", 3.0);
  EXPECT_EQ(supine.end, SessionEnd::kRefused) << supine.reason;
  EXPECT_EQ(supine.exit_code(), 1);
  const SessionResult standing = run(kBoard, "cpm-knee", "pid");
  ASSERT_EQ(standing.end, SessionEnd::kCompleted) << standing.reason;
  // Without a gravity model PID cannot carry the patient's thigh through the gait: the hip's
  // integrator winds up on the swing, its output stage holds the current at the torque cap
  // (under the over-current limit) and the thigh falls behind: a tracking-error stop.
  const SessionResult gait = run(kBoard, kGait70, "pid");
  EXPECT_EQ(gait.end, SessionEnd::kFault) << gait.reason;
  ASSERT_FALSE(gait.faults.empty());
  EXPECT_EQ(gait.faults.front().code, FaultCode::kTrackingError);
  EXPECT_LT(gait.peak_current_A[0], load_board_config(kBoard).limits.joints[0].current_max_A);
  EXPECT_EQ(gait.faults.front().joint, 0);
  expect_telemetry_agrees(gait);
}

TEST(Acceptance, SessionsAreDeterministic) {
  const SessionResult a = run(kBoard, "cpm-knee", "computed-torque");
  const SessionResult b = run(kBoard, "cpm-knee", "computed-torque");
  ASSERT_EQ(a.telemetry.size(), b.telemetry.size());
  for (std::size_t k = 0; k < a.telemetry.size(); ++k) {
    ASSERT_EQ(a.telemetry[k].q_rad, b.telemetry[k].q_rad) << k;
    ASSERT_EQ(a.telemetry[k].duty, b.telemetry[k].duty) << k;
  }
}

TEST(Acceptance, InjectedEstopIsDetectedAndEndsTheSessionInAFault) {
  SessionOptions o;
  o.board_path = kBoard;
  o.exercise = "cpm-knee";
  o.injections.push_back(parse_injection("estop@1.5"));
  const SessionResult r = run_session(o);
  EXPECT_EQ(r.end, SessionEnd::kFault);
  EXPECT_EQ(r.exit_code(), 2);
  ASSERT_EQ(r.injections.size(), 1u);
  ASSERT_TRUE(r.injections[0].t_inject_s.has_value());
  EXPECT_NEAR(*r.injections[0].t_inject_s, 1.5, 1e-6);
  ASSERT_TRUE(r.injections[0].t_detect_s.has_value());
  EXPECT_GE(*r.injections[0].t_detect_s, *r.injections[0].t_inject_s);
  EXPECT_LE(*r.injections[0].t_detect_s - *r.injections[0].t_inject_s, 0.005);
  ASSERT_FALSE(r.faults.empty());
  EXPECT_EQ(r.faults.front().code, FaultCode::kEstop);
  // Drives off from the detection on.
  for (const TelemetryRecord& t : r.telemetry) {
    if (t.t_s > *r.injections[0].t_detect_s + 1e-9) {
      for (float d : t.duty) ASSERT_EQ(d, 0.0f);
    }
  }
}

TEST(Acceptance, InjectedOverrunsAreCountedByTheLoop) {
  SessionOptions o;
  o.board_path = kBoard;
  o.exercise = "cpm-knee";
  o.injections.push_back(parse_injection("overruns:3@1"));
  const SessionResult r = run_session(o);
  // Three stalled cycles of 1.5 periods: three cycles overran, and the loop fell 1.5 periods
  // behind, so the start times 1.001 to 1.004 s passed while they ran (the fourth cycle wakes
  // at 1.0045 s): four missed start times in a row, below the board's 5.
  EXPECT_EQ(r.overruns, 3u);
  EXPECT_EQ(r.timing.max_consecutive_overruns, 4);
  EXPECT_EQ(r.timing.missed_slots, 4u);
  EXPECT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
}

}  // namespace
}  // namespace llrr::firmware
