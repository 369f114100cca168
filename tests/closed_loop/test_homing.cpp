// End-stop homing (firmware/referencing/homing.h) on the plant backend, in a world of the robot
// alone (tests/closed_loop/homing/robot-alone.yaml: stops 3 deg beyond the hard limits,
// stiffness 3000 N m/rad, incremental encoders from arbitrary power-up counts, no joint sensors)
// with the board tests/closed_loop/homing/board.yaml (commissioning, a homing: section).
//
// What is checked against the truth (the plant's true angles, never seen by the firmware):
// - from several start poses (fixed and seeded random) and power-up counts, `--home` with
//   cpm-knee homes every joint, the motor-derived angle then differs from the true one by at
//   most the stop's deflection at its deepest (truth's peak contact torque / stiffness) plus
//   one motor count, which in turn is below the static bound: one count plus the deflection
//   under the largest push that can hold the joint in its stop (the current cap's torque, the
//   full-lever gravity of the links it carries, breakaway friction) over the world's stiffness;
// - the peak contact torque is below the energy bound of a joint arriving at the homing speed
//   cap against that push: F + sqrt(F^2 + k J v^2) + c v;
// - the cpm-knee session that follows completes without a jump at its start;
// - refusals (no --home, a patient attached, joint sensors, absolute encoders, bad values);
// - a stop missing from the world ends in homing-travel-limit, a clamped joint in
//   homing-blocked, a joint given too little time in homing-timeout, each on that joint,
//   exit 2, and the joints not being homed stayed put.
#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "firmware/app/session.h"
#include "firmware/config/board_config.h"
#include "tests/closed_loop/homing/homing_bounds.h"
#include "tests/closed_loop/world_support.h"
#include "tests/support/run_command.h"
#include "hal/angle_counts.h"

namespace llrr::firmware {
namespace {

using world_test::kDeg;
using homing_test::joint_bounds;
using homing_test::kStopStiffness_Nm_rad;
const std::string kSrc = LLRR_SOURCE_DIR;
const std::string kHomeDir = kSrc + "/tests/closed_loop/homing/";
const std::string kHomingBoard = kHomeDir + "board.yaml";
const std::string kHomingWorld = kHomeDir + "robot-alone.yaml";
const std::string kBin = std::string(LLRR_BIN_DIR) + "/llrr-firmware";

// A copy of a test file under the temp dir with lines replaced (by the key that starts them)
// and the robot and world paths made absolute, so the copy resolves them from anywhere.
std::string derived(const std::string& src, const std::string& name,
                    const std::vector<std::pair<std::string, std::string>>& replace) {
  std::ifstream in(src);
  std::ostringstream out;
  std::string line;
  std::size_t replaced = 0;
  while (std::getline(in, line)) {
    if (line.rfind("robot: ", 0) == 0) line = "robot: " + kSrc + "/boards/sim/robot.yaml";
    if (line.rfind("    world: ", 0) == 0) line = "    world: " + kHomingWorld;
    for (const auto& [key, text] : replace) {
      if (line.rfind(key, 0) == 0) {
        line = text;
        ++replaced;
      }
    }
    out << line << "\n";
  }
  EXPECT_EQ(replaced, replace.size()) << "a replaced key is missing from " << src;
  const auto path = std::filesystem::path(::testing::TempDir()) / ("llrr_homing_" + name + ".yaml");
  world_test::write_atomically(path, out.str());
  return path.string();
}

SessionOptions homing_options(const std::string& exercise, const std::string& world = "") {
  SessionOptions o;
  o.board_path = kHomingBoard;
  o.exercise = exercise;
  o.home = true;
  o.world = world;
  o.plots = false;
  return o;
}

struct StartCase {
  std::string label;
  std::array<double, 3> q_deg{};
  std::array<std::int64_t, 3> counts{};
};

std::vector<StartCase> start_cases() {
  std::vector<StartCase> c = {
      {"neutral", {-90, 0, 90}, {123456, -987654, 2147480000}},
      {"hip-flexed-knee-bent", {-80, -30, 110}, {0, 0, 0}},
      {"hip-extended-ankle-down", {-100, -5, 70}, {-2147483000, 5, 777}},
      {"knee-bent-45", {-95, -45, 100}, {42, -42, 1000000}},
  };
  // Seeded random poses: hip within 10 deg of hanging, knee 0..45 deg flexed, the ankle's
  // mid-range; counts anywhere on the int32 circle.
  std::mt19937_64 g(20261218);
  for (int k = 0; k < 3; ++k) {
    StartCase s;
    s.label = "random-" + std::to_string(k);
    s.q_deg = {world_test::uniform(g, -100, -80), world_test::uniform(g, -45, 0), world_test::uniform(g, 70, 110)};
    for (auto& n : s.counts) n = static_cast<std::int64_t>(world_test::uniform(g, -2147483648.0, 2147483647.0));
    c.push_back(s);
  }
  return c;
}

TEST(Homing, FromManyStartPosesTheOffsetsMatchTheTruthWithinTheStopsDeflectionAndCpmKneeCompletes) {
  const BoardConfig board = load_board_config(kHomingBoard);
  ASSERT_TRUE(board.homing.has_value());
  const auto bounds = joint_bounds(board);
  for (const StartCase& s : start_cases()) {
    SCOPED_TRACE(s.label);
    std::ostringstream counts;
    counts << "encoders: {start_counts: [" << s.counts[0] << ", " << s.counts[1] << ", " << s.counts[2] << "]}";
    const std::string world = derived(kHomingWorld, "world_" + s.label, {{"encoders:", counts.str()}});
    world_test::TruthProbe probe;
    SessionOptions o = homing_options("cpm-knee", world);
    o.start_q_deg = s.q_deg;
    o.probe = &probe;
    const SessionResult r = run_session(o);
    ASSERT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
    ASSERT_TRUE(r.referencing.has_value());
    EXPECT_EQ(r.referencing->method, "homing");
    EXPECT_TRUE(r.referencing->ok);
    ASSERT_TRUE(r.truth.has_value());
    ASSERT_FALSE(r.telemetry.empty());
    ASSERT_FALSE(probe.q_true_rad.empty());
    for (std::size_t j = 0; j < 3; ++j) {
      SCOPED_TRACE(hal::kJointNames[j]);
      // The first cycle's estimate (straight from the counts and the homed offset) against the
      // true angle at the same instant.
      const double err = static_cast<double>(r.telemetry.front().q_rad[j]) - probe.q_true_rad.front()[j];
      const double peak = r.truth->end_stop_peak_torque_Nm[j];
      std::printf("%-24s %-5s offset error %+.4f deg, deepest deflection %.4f deg (peak %.2f N m; bound %.1f), "
                  "static bound %.3f deg, start step %.4f deg, homing %.3f s\n",
                  s.label.c_str(), hal::kJointNames[j], err * kDeg, peak / kStopStiffness_Nm_rad * kDeg, peak,
                  bounds[j].peak_torque_Nm, bounds[j].static_error_rad * kDeg, r.start_step_deg[j],
                  r.referencing->t_s);
      EXPECT_GT(peak, 0.0) << "the joint never touched its stop";
      EXPECT_LE(peak, bounds[j].peak_torque_Nm);
      EXPECT_LE(std::fabs(err), peak / kStopStiffness_Nm_rad + bounds[j].count_rad);
      EXPECT_LE(std::fabs(err), bounds[j].static_error_rad);
      EXPECT_LT(r.start_step_deg[j], 0.1);
      // Only the homed stop was touched: the truth stayed inside the other stop.
      const double other_stop_deg = (board.homing->joints[j].at_max ? board.limits.joints[j].hard_min_rad
                                                                   : board.limits.joints[j].hard_max_rad) * kDeg;
      if (board.homing->joints[j].at_max) {
        EXPECT_GT(r.truth->min_q_deg[j], other_stop_deg);
      } else {
        EXPECT_LT(r.truth->max_q_deg[j], other_stop_deg);
      }
    }
  }
}

TEST(Homing, WithoutHomeTheBoardIsRefusedNamingHomeAndCommissioning) {
  SessionOptions o = homing_options("cpm-knee");
  o.home = false;
  const SessionResult r = run_session(o);
  EXPECT_EQ(r.end, SessionEnd::kRefused);
  EXPECT_NE(r.reason.find("--home"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("commissioning"), std::string::npos) << r.reason;
  EXPECT_EQ(r.cycles, 0u);
  EXPECT_FALSE(r.truth.has_value()) << "nothing was started";
}

TEST(Homing, ABoardWithAPatientAttachedRefusesHome) {
  SessionOptions o = homing_options("cpm-knee");
  o.edit_board = [](BoardConfig& b) { b.commissioning = false; };
  const SessionResult r = run_session(o);
  EXPECT_EQ(r.end, SessionEnd::kRefused);
  EXPECT_NE(r.reason.find("--home refused"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("commissioning: false"), std::string::npos) << r.reason;
  EXPECT_FALSE(r.truth.has_value());
}

TEST(Homing, HomeIsNotApplicableWithJointSensorsOrAbsoluteEncoders) {
  {
    SessionOptions o = homing_options("cpm-knee");
    o.board_path = kSrc + "/boards/sim/board.yaml";
    o.edit_board = [](BoardConfig& b) {
      b.encoders.absolute = true;
      b.joint_sensors.reset();
    };
    const SessionResult r = run_session(o);
    EXPECT_EQ(r.end, SessionEnd::kRefused);
    EXPECT_NE(r.reason.find("--home is not applicable"), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find("absolute encoders"), std::string::npos) << r.reason;
  }
  {
    SessionOptions o = homing_options("cpm-knee");
    o.edit_board = [](BoardConfig& b) { b.joint_sensors = JointSensorBoardConfig{}; };
    const SessionResult r = run_session(o);
    EXPECT_EQ(r.end, SessionEnd::kRefused);
    EXPECT_NE(r.reason.find("--home is not applicable"), std::string::npos) << r.reason;
    EXPECT_NE(r.reason.find("joint_sensors"), std::string::npos) << r.reason;
  }
}

TEST(Homing, BadHomingValuesAreRefusedNamingFileKeyAndValue) {
  struct Bad {
    std::string line, key, value, why;
  };
  const std::string hip = "  hip:   {stop: min, stop_deg: -108, current_threshold_A: 8, current_cap_A: 12";
  const std::vector<Bad> bad = {
      {"  hip:   {stop: middle, stop_deg: -108, current_threshold_A: 8}", "homing.hip.stop", "middle", "min or max"},
      {"  hip:   {stop: min, stop_deg: -100, current_threshold_A: 8}", "homing.hip.stop_deg", "-100",
       "at or beyond hard_min_deg"},
      {"  hip:   {stop: min, stop_deg: -140, current_threshold_A: 8}", "homing.hip.stop_deg", "-140", "beyond"},
      {"  hip:   {stop: min, stop_deg: -108, current_threshold_A: 30}", "homing.hip.current_threshold_A", "30",
       "current_max_A"},
      {"  hip:   {stop: min, stop_deg: -108}", "homing.hip", "", "current_threshold_A"},
      {"  hip:   {stop: min, stop_deg: -108, current_threshold_A: 8, current_cap_A: 8.5}", "homing.hip.current_cap_A",
       "8.5", "1.1 x current_threshold_A"},
      {hip + ", backoff_deg: 4}", "homing.hip.backoff_deg", "4", "not within its soft limits"},
      {hip + ", approach_speed_deg_s: 0}", "homing.hip.approach_speed_deg_s", "0", "0.5"},
      {hip + ", hold_ms: 1}", "homing.hip.hold_ms", "1", "5"},
      {hip + ", travel_max_deg: 0}", "homing.hip.travel_max_deg", "0", "1"},
      {hip + ", velocity_max_deg_s: 6}", "homing.hip.velocity_max_deg_s", "6", "1.5 x approach_speed_deg_s"},
      {hip + ", timeout_s: 1}", "homing.hip.timeout_s", "1", "shorter than"},
      {hip + ", speed: 3}", "speed", "", "unknown"},
  };
  for (std::size_t k = 0; k < bad.size(); ++k) {
    SCOPED_TRACE(bad[k].line);
    const std::string file = derived(kHomingBoard, "bad_" + std::to_string(k), {{"  hip:   {stop:", bad[k].line}});
    try {
      (void)load_board_config(file);
      ADD_FAILURE() << "accepted";
    } catch (const sim::yaml::ConfigError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(file), std::string::npos) << m;
      EXPECT_NE(m.find(bad[k].key), std::string::npos) << m;
      if (!bad[k].value.empty()) {
        EXPECT_NE(m.find("= " + bad[k].value), std::string::npos) << m;
      }
      EXPECT_NE(m.find(bad[k].why), std::string::npos) << m;
    }
  }
}

TEST(Homing, TheDefaultsParkInsideTheSoftLimitsAndReachTheStopFromTheOtherOne) {
  const BoardConfig b = load_board_config(kHomingBoard);
  ASSERT_TRUE(b.homing.has_value());
  for (std::size_t j = 0; j < 3; ++j) {
    SCOPED_TRACE(hal::kJointNames[j]);
    const HomingJointConfig& h = b.homing->joints[j];
    const JointSafetyLimits& l = b.limits.joints[j];
    // The back-off ends where the session may enable: inside the soft limits.
    const double park = h.at_max ? h.stop_rad - h.backoff_rad : h.stop_rad + h.backoff_rad;
    EXPECT_GT(park, l.soft_min_rad);
    EXPECT_LT(park, l.soft_max_rad);
    // From the other stop (3 deg beyond the other hard limit in the world) the joint clears
    // 2 deg and then travels to this stop: within the travel limit.
    const double other = h.at_max ? l.hard_min_rad - 3.0 / kDeg : l.hard_max_rad + 3.0 / kDeg;
    EXPECT_GT(h.travel_max_rad, std::fabs(h.stop_rad - other) + 2.0 / kDeg);
    // And within the time: clear, travel at the approach speed, back off.
    EXPECT_GT(h.timeout_s, (h.travel_max_rad + 2.0 / kDeg + h.backoff_rad) / h.approach_rad_s);
    EXPECT_GE(h.velocity_max_rad_s, 1.5 * h.approach_rad_s);
  }
}

// The joints that were not being homed when it failed: the ankle (homed first, parked) and
// the hip (not yet homed) stayed where they were, within this (the knee's motion couples
// into them through the leg's dynamics; the holds take it up).
constexpr double kStayedPut_deg = 0.5;

TEST(Homing, AStopMissingFromTheWorldEndsInTravelLimitOnThatJointAndNothingElseMoves) {
  const std::string world =
      derived(kHomingWorld, "no_knee_stop",
              {{"  knee:  {min_deg", "  knee:  {present: false, min_deg: -128, max_deg: 10}"}});
  SessionOptions o = homing_options("cpm-knee", world);
  o.edit_board = [](BoardConfig& b) { b.homing->joints[1].travel_max_rad = 30.0 / kDeg; };
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kFault) << r.reason;
  EXPECT_EQ(r.exit_code(), 2);
  ASSERT_TRUE(r.referencing.has_value());
  EXPECT_FALSE(r.referencing->ok);
  EXPECT_EQ(r.referencing->failure, "homing-travel-limit");
  EXPECT_EQ(r.referencing->failure_joint, 1);
  EXPECT_NE(r.reason.find("homing-travel-limit on the knee"), std::string::npos) << r.reason;
  EXPECT_EQ(r.cycles, 0u) << "the session never started";
  ASSERT_TRUE(r.truth.has_value());
  std::printf("missing stop: %s\n  truth min %.3f / %.3f / %.3f  max %.3f / %.3f / %.3f  final %.3f / %.3f / %.3f\n",
              r.reason.c_str(), r.truth->min_q_deg[0], r.truth->min_q_deg[1], r.truth->min_q_deg[2],
              r.truth->max_q_deg[0], r.truth->max_q_deg[1], r.truth->max_q_deg[2], r.truth->final_q_deg[0],
              r.truth->final_q_deg[1], r.truth->final_q_deg[2]);
  // The knee went 30 deg past where it started (0) in search of its stop, and no further.
  EXPECT_GT(r.truth->max_q_deg[1], 30.0);
  EXPECT_LT(r.truth->max_q_deg[1], 31.0);
  EXPECT_EQ(r.truth->end_stop_peak_torque_Nm[1], 0.0);
  // The hip, never homed, held its start (-90).
  EXPECT_GT(r.truth->min_q_deg[0], -90.0 - kStayedPut_deg);
  EXPECT_LT(r.truth->max_q_deg[0], -90.0 + kStayedPut_deg);
  // The ankle, homed first, is parked 10 deg off its stop (128) and stayed there.
  EXPECT_NEAR(r.truth->final_q_deg[2], 118.0, kStayedPut_deg);
}

TEST(Homing, AClampedJointEndsInBlockedOnThatJointAndNothingElseMoves) {
  // The knee held within +-1 deg of its start by a clamp (stops at -1 and +1 deg).
  const std::string world = derived(kHomingWorld, "clamped_knee",
                                    {{"  knee:  {min_deg", "  knee:  {min_deg: -1, max_deg: 1, stiffness_Nm_rad: 3000, "
                                                           "damping_Nm_s_rad: 30}"}});
  SessionOptions o = homing_options("cpm-knee", world);
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kFault) << r.reason;
  ASSERT_TRUE(r.referencing.has_value());
  EXPECT_EQ(r.referencing->failure, "homing-blocked");
  EXPECT_EQ(r.referencing->failure_joint, 1);
  EXPECT_NE(r.reason.find("homing-blocked on the knee"), std::string::npos) << r.reason;
  ASSERT_TRUE(r.truth.has_value());
  std::printf("clamped knee: %s\n  truth min %.3f / %.3f / %.3f  max %.3f / %.3f / %.3f\n", r.reason.c_str(),
              r.truth->min_q_deg[0], r.truth->min_q_deg[1], r.truth->min_q_deg[2], r.truth->max_q_deg[0],
              r.truth->max_q_deg[1], r.truth->max_q_deg[2]);
  EXPECT_GT(r.truth->min_q_deg[1], -1.0 - kStayedPut_deg);
  EXPECT_LT(r.truth->max_q_deg[1], 1.0 + kStayedPut_deg);
  EXPECT_GT(r.truth->min_q_deg[0], -90.0 - kStayedPut_deg);
  EXPECT_LT(r.truth->max_q_deg[0], -90.0 + kStayedPut_deg);
  EXPECT_NEAR(r.truth->final_q_deg[2], 118.0, kStayedPut_deg);
}

TEST(Homing, AJointThatTakesLongerThanItsTimeoutEndsInTimeoutOnThatJoint) {
  // The knee needs 2 s from the neutral to its stop 10 deg away at 5 deg/s; give it 1 s.
  SessionOptions o = homing_options("cpm-knee");
  o.edit_board = [](BoardConfig& b) { b.homing->joints[1].timeout_s = 1.0; };
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kFault) << r.reason;
  ASSERT_TRUE(r.referencing.has_value());
  EXPECT_EQ(r.referencing->failure, "homing-timeout");
  EXPECT_EQ(r.referencing->failure_joint, 1);
  EXPECT_NE(r.reason.find("homing-timeout on the knee"), std::string::npos) << r.reason;
  ASSERT_TRUE(r.truth.has_value());
  EXPECT_EQ(r.truth->end_stop_peak_torque_Nm[1], 0.0) << "the knee never reached its stop";
  EXPECT_GT(r.truth->min_q_deg[0], -90.0 - kStayedPut_deg);
  EXPECT_LT(r.truth->max_q_deg[0], -90.0 + kStayedPut_deg);
}

TEST(Homing, AnOperatorStopDuringHomingReleasesTheDrivesAtOnceAndEndsStopped) {
  const std::atomic<int> signals{1};  // llrr-firmware's SIGINT/SIGTERM count
  SessionOptions o = homing_options("cpm-knee");
  o.stop_signals = &signals;
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kStopped) << r.reason;
  EXPECT_EQ(r.exit_code(), 4);
  ASSERT_TRUE(r.referencing.has_value());
  EXPECT_EQ(r.referencing->failure, "homing-stopped");
  EXPECT_NE(r.reason.find("stopped by a signal during homing"), std::string::npos) << r.reason;
  ASSERT_TRUE(r.truth.has_value());
  for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(r.truth->end_stop_peak_torque_Nm[j], 0.0);
  // Released on its first cycle: the limb moved no more than it sags in a millisecond.
  const std::array<double, 3> start{-90, 0, 90};
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(r.truth->min_q_deg[j], start[j], 0.01);
    EXPECT_NEAR(r.truth->max_q_deg[j], start[j], 0.01);
  }
}

TEST(Homing, CliHomeAloneHomesAndWithoutHomeTheBoardIsRefused) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / "llrr_homing_cli";
  std::filesystem::remove_all(dir);
  const llrr::test::CommandResult home =
      llrr::test::run_command(kBin + " --board " + kHomingBoard + " --home --no-plots --out " + dir.string());
  ASSERT_EQ(home.exit_code, 0) << home.err;
  std::ifstream in(dir / "summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["end"], "completed");
  EXPECT_EQ(j["referencing"]["method"], "homing");
  EXPECT_EQ(j["referencing"]["ok"], true);
  EXPECT_TRUE(j["referencing"]["failure"].is_null());
  EXPECT_GT(j["referencing"]["t_s"].get<double>(), 1.0);
  for (int k = 0; k < 3; ++k) EXPECT_GT(j["truth"]["end_stop_peak_torque_Nm"][k].get<double>(), 0.0);

  const llrr::test::CommandResult refused =
      llrr::test::run_command(kBin + " --board " + kHomingBoard + " --exercise cpm-knee --no-plots --out " +
                              (dir / "refused").string());
  EXPECT_EQ(refused.exit_code, 1);
  EXPECT_NE(refused.err.find("--home"), std::string::npos) << refused.err;
  EXPECT_NE(refused.err.find("commissioning"), std::string::npos) << refused.err;

  const llrr::test::CommandResult neither =
      llrr::test::run_command(kBin + " --board " + kHomingBoard + " --no-plots --out " + (dir / "neither").string());
  EXPECT_EQ(neither.exit_code, 1);
  EXPECT_NE(neither.err.find("--exercise"), std::string::npos) << neither.err;
}

}  // namespace
}  // namespace llrr::firmware
