// Closed loop: the end of a session (firmware/safety/README.md, "Ending a session"). After the
// exercise the leg moves slowly to the board's rest pose, the holding torque is ramped to zero
// while the drives brake, and the drives go off only once the leg stands still. Judged by the
// plant's truth through its documented hooks: summary truth.moved_after_power_off_deg (the
// largest true movement since each bridge last went off) must stay within 2 deg on every joint,
// observed 3 s after the drives went off, until standstill (truth.standstill). A probe logs the
// true angles and the bridges every cycle, a second measurement of the same figure. Disabling
// straight from the hold, the old ending, moves the leg far more: the check can fail.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "firmware/app/session.h"
#include "hal/plant/plant_hardware.h"

namespace llrr::firmware {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kAllowedDeg = 2.0;
constexpr double kObserve_s = 3.0;
const std::string kBoards = std::string(LLRR_SOURCE_DIR) + "/boards/sim/";

struct Cycle {
  std::array<double, 3> q_true_rad{};
  bool any_bridge_on = false;
};

class Probe final : public SessionProbe {
 public:
  Probe() { log.reserve(80000); }
  void cycle_done(std::uint64_t, double, Supervisor&, hal::PlantHardware* plant) noexcept override {
    if (plant == nullptr || log.size() == log.capacity()) return;
    Cycle c;
    for (std::size_t j = 0; j < 3; ++j) {
      c.q_true_rad[j] = plant->plant().state().q_rad[static_cast<Eigen::Index>(j)];
      c.any_bridge_on = c.any_bridge_on || plant->bridge_on(j);
    }
    log.push_back(c);
  }
  std::vector<Cycle> log;
};

struct EndRun {
  SessionResult result;
  std::array<double, 3> probe_moved_deg{};  // the probe's figure, per joint
  std::array<double, 3> q_off_deg{};        // true angles when the last bridge went off
  double watched_s = 0.0;                   // cycles logged after that, in s
};

struct Case {
  std::string board, exercise, controller, world;
  double duration_s = 0.0;  // > 0: the session ends then (--duration), mid-exercise
  std::optional<double> guidance_percent{};  // impedance only
};

EndRun run_to_the_end(const Case& c, bool end_sequence = true, std::optional<std::array<double, 3>> start_q_deg = {}) {
  EndRun out;
  Probe probe;
  SessionOptions o;
  o.board_path = kBoards + c.board;
  o.exercise = c.exercise;
  o.controller = c.controller;
  if (!c.world.empty()) o.world = kBoards + "worlds/" + c.world;
  o.start_q_deg = start_q_deg;
  o.duration_s = c.duration_s;
  o.guidance_percent = c.guidance_percent;
  o.plots = false;
  o.keep_telemetry = false;
  o.observe_after_end_s = kObserve_s;
  o.probe = &probe;
  o.edit_board = [end_sequence](BoardConfig& b) { b.session_end.enabled = end_sequence; };
  out.result = run_session(o);
  std::optional<std::size_t> off;
  for (std::size_t k = 0; k < probe.log.size(); ++k) {
    if (probe.log[k].any_bridge_on) {
      off.reset();
    } else if (!off && k > 0) {
      off = k;
    }
  }
  if (off) {
    for (std::size_t j = 0; j < 3; ++j) out.q_off_deg[j] = probe.log[*off].q_true_rad[j] / kDeg;
    for (std::size_t k = *off; k < probe.log.size(); ++k) {
      for (std::size_t j = 0; j < 3; ++j) {
        out.probe_moved_deg[j] =
            std::max(out.probe_moved_deg[j], std::fabs(probe.log[k].q_true_rad[j] / kDeg - out.q_off_deg[j]));
      }
    }
    out.watched_s = static_cast<double>(probe.log.size() - *off) * 1e-3;
  }
  return out;
}

std::string name_of(const Case& c) {
  const auto slash = c.exercise.rfind('/');
  return c.board + " " + (c.exercise.empty() ? "hold" : c.exercise.substr(slash == std::string::npos ? 0 : slash + 1)) +
         " " + c.controller + " " + (c.world.empty() ? "(board's world)" : c.world) +
         (c.duration_s > 0.0 ? " --duration " + std::to_string(c.duration_s) : "");
}

void report(const Case& c, const EndRun& r) {
  std::array<double, 3> m{};
  if (r.result.truth) {
    for (std::size_t j = 0; j < 3; ++j) m[j] = r.result.truth->moved_after_power_off_deg[j].value_or(-1.0);
  }
  std::printf("[figures] %s: drives off at (%.2f, %.2f, %.2f) deg; moved after: hip %.4f, knee %.4f, ankle %.4f deg "
              "(truth), probe %.4f / %.4f / %.4f deg, watched %.2f s\n",
              name_of(c).c_str(), r.q_off_deg[0], r.q_off_deg[1], r.q_off_deg[2], m[0], m[1], m[2],
              r.probe_moved_deg[0], r.probe_moved_deg[1], r.probe_moved_deg[2], r.watched_s);
}

void expect_still_after_power_off(const Case& c, const EndRun& r) {
  SCOPED_TRACE(name_of(c));
  ASSERT_EQ(r.result.end, SessionEnd::kCompleted) << r.result.reason;
  ASSERT_TRUE(r.result.truth.has_value());
  const PlantTruth& t = *r.result.truth;
  EXPECT_TRUE(t.standstill_reached) << "observed until standstill";
  EXPECT_GE(r.watched_s, kObserve_s - 2e-3);
  for (std::size_t j = 0; j < 3; ++j) {
    ASSERT_TRUE(t.moved_after_power_off_deg[j].has_value()) << hal::kJointNames[j];
    EXPECT_LE(*t.moved_after_power_off_deg[j], kAllowedDeg) << hal::kJointNames[j];
    EXPECT_LE(r.probe_moved_deg[j], kAllowedDeg) << hal::kJointNames[j];
    // The two measurements of the same movement agree (the probe samples once a cycle).
    EXPECT_NEAR(r.probe_moved_deg[j], *t.moved_after_power_off_deg[j], 0.05) << hal::kJointNames[j];
  }
}

// Where the drives went off (true angles, model degrees), joint by joint.
void expect_off_at(const EndRun& r, const std::array<double, 3>& pose_deg, const std::array<double, 3>& tol_deg) {
  for (std::size_t j = 0; j < 3; ++j) EXPECT_NEAR(r.q_off_deg[j], pose_deg[j], tol_deg[j]) << hal::kJointNames[j];
}

class UprightEnd : public ::testing::TestWithParam<Case> {};

// Upright, the drives go off at the board's rest pose (-90, -3, 42), within 1 deg true.
TEST_P(UprightEnd, NoJointMovesMoreThanTwoDegreesAfterTheDrivesGoOff) {
  const Case& c = GetParam();
  const EndRun r = run_to_the_end(c);
  report(c, r);
  expect_still_after_power_off(c, r);
  expect_off_at(r, {-90.0, -3.0, 42.0}, {1.0, 1.0, 1.0});
}

// PID does not carry gait-70 (a tracking-error stop at the hip within its first 5 s in each of
// these worlds: test_acceptance), so the gait ends under computed torque only. In the heavy-leg
// world the hip's winding estimate trips during the 20 s gait (fault 33, as before the end
// sequence existed), so that session is ended at 12 s, mid-cycle: the raised leg is brought down.
INSTANTIATE_TEST_SUITE_P(
    Worlds, UprightEnd,
    ::testing::Values(Case{"board.yaml", "cpm-knee", "computed-torque", "nominal.yaml"},
                      Case{"board.yaml", "cpm-knee", "computed-torque", "heavy-leg.yaml"},
                      Case{"board.yaml", "cpm-knee", "computed-torque", "light-leg.yaml"},
                      Case{"board.yaml", "cpm-knee", "pid", "nominal.yaml"},
                      Case{"board.yaml", "cpm-knee", "pid", "heavy-leg.yaml"},
                      Case{"board.yaml", "cpm-knee", "pid", "light-leg.yaml"},
                      Case{"board.yaml", kBoards + "exercises/gait-70.yaml", "computed-torque", "nominal.yaml"},
                      Case{"board.yaml", kBoards + "exercises/gait-70.yaml", "computed-torque", "heavy-leg.yaml", 12.0},
                      Case{"board.yaml", kBoards + "exercises/gait-70.yaml", "computed-torque", "light-leg.yaml"}));

class SeatedEnd : public ::testing::TestWithParam<Case> {};

// Seated (the robot alone, its world's seat under the thigh): the thigh is set down on the
// seat at q1 = -50 before the drives go off; it sinks into it by less than 0.5 deg. cpm-ankle's
// five repetitions would overheat the hip holding the leg (refused), so it is ended at 8 s.
TEST_P(SeatedEnd, NoJointMovesMoreThanTwoDegreesAfterTheDrivesGoOff) {
  const Case& c = GetParam();
  const EndRun r = run_to_the_end(c);
  report(c, r);
  expect_still_after_power_off(c, r);
  expect_off_at(r, {-50.0, -40.0, 90.0}, {0.5, 1.0, 1.0});
}

INSTANTIATE_TEST_SUITE_P(Seat, SeatedEnd,
                         ::testing::Values(Case{"seated.yaml", "cpm-knee", "computed-torque", ""},
                                           Case{"seated.yaml", "cpm-knee", "pid", ""},
                                           Case{"seated.yaml", "cpm-ankle", "computed-torque", "", 8.0}));

// A compliant controller (impedance at 30 % guidance, the patient leading) first stiffens to
// full guidance, then leads the rest move: without that the foot, left to its weight, fell
// behind the move by more than the 5 deg tracking limit of full guidance (a tracking-error
// fault at the end, when the limit had narrowed back from the corridor with the guidance).
TEST(SessionEnd, TheImpedanceControllerLeadsTheRestMoveAtFullGuidance) {
  const Case c{"board.yaml", "cpm-knee", "impedance", "nominal.yaml", 1.0, 30.0};
  const EndRun r = run_to_the_end(c);
  report(c, r);
  expect_still_after_power_off(c, r);
  // A compliant controller's static error against the drive's friction (2.3 deg measured at the
  // ankle): within the board's 5 deg tracking-error limit, the supervisor's own bound.
  EXPECT_NEAR(r.q_off_deg[2], 42.0, 5.0);
}

// The old ending, disabling straight from the hold the exercise's stop ended in (cpm-knee
// ends with the leg hanging and the foot at a right angle): the foot sinks, braked, by more
// than 10 deg in the 3 s watched (16.3 deg measured), the knee by ~4.
TEST(SessionEnd, DisablingStraightFromTheHoldLetsTheFootDrop) {
  const Case c{"board.yaml", "cpm-knee", "computed-torque", "nominal.yaml"};
  const EndRun r = run_to_the_end(c, false);
  report(c, r);
  ASSERT_EQ(r.result.end, SessionEnd::kCompleted) << r.result.reason;
  ASSERT_TRUE(r.result.truth && r.result.truth->moved_after_power_off_deg[2]);
  EXPECT_NEAR(r.q_off_deg[2], 90.0, 1.0);
  EXPECT_GT(*r.result.truth->moved_after_power_off_deg[2], 5.0 * kAllowedDeg);
}

// A raised leg held to the end of a hold-only session (hip flexed 20, knee flexed 30): without
// the end sequence the thigh and the shank fall once the drives let go; with it they are
// brought down first.
TEST(SessionEnd, ARaisedLegIsBroughtDownBeforeTheDrivesGoOff) {
  const Case c{"board.yaml", "", "computed-torque", "nominal.yaml", 1.0};
  const std::array<double, 3> raised{-70.0, -30.0, 60.0};
  const EndRun with = run_to_the_end(c, true, raised);
  report(c, with);
  expect_still_after_power_off(c, with);
  EXPECT_NEAR(with.q_off_deg[0], -90.0, 1.0);
  const EndRun without = run_to_the_end(c, false, raised);
  report(c, without);
  ASSERT_EQ(without.result.end, SessionEnd::kCompleted) << without.result.reason;
  ASSERT_TRUE(without.result.truth && without.result.truth->moved_after_power_off_deg[0]);
  EXPECT_GT(*without.result.truth->moved_after_power_off_deg[0], 10.0);
  EXPECT_GT(*without.result.truth->moved_after_power_off_deg[1], 10.0);
}

// The lowering ramps the output linearly to zero: the telemetry's applied voltage falls with
// it, and the drives stay enabled (their records show the bridges on) until it is zero.
TEST(SessionEnd, TheHoldingTorqueIsRampedDownBeforeTheDrivesGoOff) {
  SessionOptions o;
  o.board_path = kBoards + "board.yaml";
  o.exercise = "cpm-knee";
  o.plots = false;
  o.keep_telemetry = true;
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
  // The last records with any output: at the rest pose, while enabled; the ramp ends with
  // every voltage at zero before the state leaves ENABLED.
  std::size_t last_enabled = 0;
  for (std::size_t k = 0; k < r.telemetry.size(); ++k) {
    if (r.telemetry[k].state == static_cast<std::uint8_t>(SafetyState::kEnabled)) last_enabled = k;
  }
  ASSERT_GT(last_enabled, 1500u);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_EQ(r.telemetry[last_enabled].voltage_V[j], 0.0) << hal::kJointNames[j];
  }
  // 1 s before the ramp's end the ankle's holding voltage is still what holds the foot.
  bool some_output = false;
  for (std::size_t k = last_enabled - 1500; k < last_enabled - 1100; ++k) {
    some_output = some_output || std::fabs(r.telemetry[k].voltage_V[2]) > 0.05;
  }
  EXPECT_TRUE(some_output);
}

// Supine, the hip cannot carry the straight leg (27.9 N m of its 27.4 N m cap): every shipped
// exercise, and a hold, is refused before anything moves, so there is no session end to judge.
TEST(SessionEnd, SupineSessionsAreRefusedBeforeAnythingMoves) {
  for (const std::string exercise : {"cpm-knee", "cpm-ankle", "cpm-hip", "gait", ""}) {
    SessionOptions o;
    o.board_path = kBoards + "supine.yaml";
    o.exercise = exercise;
    o.duration_s = exercise.empty() ? 2.0 : 0.0;
    o.plots = false;
    const SessionResult r = run_session(o);
    EXPECT_EQ(r.end, SessionEnd::kRefused) << exercise << ": " << r.reason;
    EXPECT_EQ(r.cycles, 0u) << exercise;
    if (exercise.empty()) {
      EXPECT_NE(r.reason.find("rest pose refused"), std::string::npos) << r.reason;
    }
  }
}

}  // namespace
}  // namespace llrr::firmware
