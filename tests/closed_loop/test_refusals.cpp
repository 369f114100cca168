// llrr-firmware refuses bad exercises and bad arguments end to end: non-zero exit, a message
// naming the problem, and nothing moves (no drive is ever enabled, no duty is ever sent).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "firmware/app/session.h"
#include "tests/support/run_command.h"

namespace llrr::firmware {
namespace {

const std::string kBin = std::string(LLRR_BIN_DIR) + "/llrr-firmware";
const std::string kBoard = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";

struct CliRun {
  int exit_code = -1;
  std::string output;  // stdout + stderr
};

CliRun run_cli(const std::string& args) {
  const llrr::test::CommandResult r = llrr::test::run_command(kBin + " " + args);
  return {r.exit_code, r.out + r.err};
}

std::string temp_dir(const std::string& name) {
  const auto d = std::filesystem::path(::testing::TempDir()) / ("llrr_refusal_" + name);
  std::filesystem::remove_all(d);
  return d.string();
}

std::string write_exercise(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::path(::testing::TempDir()) / (name + ".yaml");
  std::ofstream(path) << text;
  return path.string();
}

TEST(CliRefusals, GoodSessionExitsZeroAndWritesItsFiles) {
  const std::string out = temp_dir("good");
  const CliRun r = run_cli("--board " + kBoard + " --exercise cpm-knee --out " + out + " --duration 1 --no-plots");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(std::filesystem::exists(out + "/telemetry.csv"));
  std::ifstream in(out + "/summary.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"exercise", "controller", "cycles", "overruns", "final_state", "rms_error_deg",
                          "max_error_deg", "peak_current_A", "max_abs_angle_deg", "faults", "injections"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["exercise"], "cpm-knee");
  EXPECT_EQ(j["rms_error_deg"].size(), 3u);
  EXPECT_EQ(j["final_state"], "disabled");
}

void expect_refused_without_motion(const std::string& exercise_arg, const std::string& needle) {
  const std::string out = temp_dir(std::to_string(std::hash<std::string>{}(exercise_arg)));
  const CliRun r = run_cli("--board " + kBoard + " --exercise " + exercise_arg + " --out " + out + " --no-plots");
  EXPECT_NE(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find(needle), std::string::npos) << r.output;
  // Nothing moved: no control cycle ever ran, so no drive was enabled and no duty sent.
  EXPECT_FALSE(std::filesystem::exists(out + "/telemetry.csv"));
  std::ifstream in(out + "/summary.json");
  ASSERT_TRUE(in.good()) << "a refusal still leaves its summary";
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["end"], "refused");
  EXPECT_EQ(j["cycles"], 0);
  EXPECT_EQ(j["final_state"], "disabled");
}

TEST(CliRefusals, UnknownBuiltinOrMissingFile) {
  expect_refused_without_motion("no-such-exercise", "no-such-exercise");
}

TEST(CliRefusals, ExerciseWithAnUnknownKey) {
  const std::string f = write_exercise("typo", "name: typo\ntype: cpm\njoint: knee\nfrom_deg: 0\nto_deg: 30\n"
                                               "speed_deg_s: 10\nrepetitons: 1\n");
  expect_refused_without_motion(f, "repetitons");
}

TEST(CliRefusals, ExerciseBeyondTheBoardLimits) {
  // 150 deg of knee flexion: beyond the supine board's soft limit (120 deg).
  const std::string f = write_exercise("too-far", "name: too-far\ntype: cpm\njoint: knee\nfrom_deg: 0\n"
                                                  "to_deg: 150\nspeed_deg_s: 20\n");
  expect_refused_without_motion(f, "exercise refused");
}

TEST(CliRefusals, BadArgumentsExitNonZeroWithAMessage) {
  const std::string ok = "--board " + kBoard + " --exercise cpm-knee --out " + temp_dir("args");
  const std::pair<std::string, std::string> cases[] = {
      {"--exercise cpm-knee --out /tmp/x", "--board"},
      {ok + " --inject encoder-jump:elbow@1", "elbow"},
      {ok + " --inject melt@1", "melt"},
      {ok + " --patient-torque knee@1", "--patient-torque"},
      {ok + " --controller lqr", "lqr"},
      {ok + " --duration -1", "--duration"},
      {ok + " --frobnicate", "frobnicate"},
      {"--board /no/such/board.yaml --exercise cpm-knee --out " + temp_dir("noboard"), "/no/such/board.yaml"},
  };
  for (const auto& [args, needle] : cases) {
    const CliRun r = run_cli(args);
    EXPECT_NE(r.exit_code, 0) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << args << "\n" << r.output;
  }
  EXPECT_FALSE(std::filesystem::exists(temp_dir("args") + "/telemetry.csv"));
}

TEST(SessionRefusals, InProcessRefusalNeverEnablesADrive) {
  SessionOptions o;
  o.board_path = kBoard;
  o.exercise = write_exercise("too-fast", "name: too-fast\ntype: cpm\njoint: knee\nfrom_deg: 0\nto_deg: 60\n"
                                          "speed_deg_s: 400\n");
  const SessionResult r = run_session(o);
  EXPECT_EQ(r.end, SessionEnd::kRefused);
  EXPECT_EQ(r.exit_code(), 1);
  EXPECT_NE(r.reason.find("exercise refused"), std::string::npos) << r.reason;
  EXPECT_EQ(r.cycles, 0u);
  EXPECT_TRUE(r.telemetry.empty());
}

}  // namespace
}  // namespace llrr::firmware
