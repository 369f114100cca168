// Worst-case bus load: the stuffing formula against hand-computed lengths, the per-cycle sum
// for a hand-worked configuration, the 60 % budget of the shipped boards, and llrr-canload.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "hal/can_protocol/bus_load.h"
#include "hal/can_protocol/can_config.h"
#include "tests/support/run_command.h"

namespace llrr::hal {
namespace {

const std::string kRoot = LLRR_SOURCE_DIR;
const std::string kBin = LLRR_BIN_DIR;

TEST(BusLoad, WorstCaseFrameLengthsMatchHandComputation) {
  // 47 framing bits + 8n data + floor((34 + 8n - 1) / 4) stuff bits:
  EXPECT_EQ(worst_case_frame_bits(0), 47 + 0 + 8);    // 33/4
  EXPECT_EQ(worst_case_frame_bits(1), 47 + 8 + 10);   // 41/4
  EXPECT_EQ(worst_case_frame_bits(2), 47 + 16 + 12);  // 49/4
  EXPECT_EQ(worst_case_frame_bits(3), 47 + 24 + 14);  // 57/4
  EXPECT_EQ(worst_case_frame_bits(8), 135);           // the classic figure for 8 bytes
}

// Joint-sensor frames in one 256-command sequence period, counted per joint without the
// codec's schedule: joint j is due at s = j, j + P, j + 2P, ... <= 255.
double joint_sensor_frames_per_cycle_by_hand(int period) {
  int frames = 0;
  for (int j = 0; j < 3; ++j) frames += (255 - j) / period + 1;
  return frames / 256.0;
}

TEST(BusLoad, JointSensorScheduleCountsMatchHandComputation) {
  EXPECT_DOUBLE_EQ(joint_sensor_frames_per_cycle_by_hand(5), 154 / 256.0);  // 52 + 51 + 51
  for (int period : {3, 4, 5, 7, 10, 64, 100, 255, 256}) {
    CanConfig c;
    c.joint_sensor_period_cycles = period;
    EXPECT_DOUBLE_EQ(joint_sensor_frames_per_cycle(c), joint_sensor_frames_per_cycle_by_hand(period)) << period;
  }
  CanConfig c;
  c.joint_sensor_period_cycles = 3;  // every command answered by exactly one joint
  EXPECT_DOUBLE_EQ(joint_sensor_frames_per_cycle(c), 1.0);
}

TEST(BusLoad, PerCycleSumForAHandWorkedConfig) {
  CanConfig c;  // heartbeat 100 ms, EMCY inhibit 100 ms, joint sensor every 5 commands, no SYNC
  const BusLoad l = worst_case_bus_load(c, 1000.0, 1e6);
  // command 135 + 3 feedback 405 + 154 joint-sensor frames of 85 bits per 256 cycles
  // + 3 heartbeats of 65 bits per 100 cycles + 3 EMCYs of 135 bits per 100 cycles.
  const double expected = 135 + 405 + 85 * 154 / 256.0 + 3 * 65 / 100.0 + 3 * 135 / 100.0;
  EXPECT_NEAR(l.bits_per_cycle, expected, 1e-9);
  EXPECT_NEAR(l.load_percent, expected * 1000 / 1e6 * 100, 1e-9);
  EXPECT_NEAR(l.bits_per_cycle, 597.1328125, 1e-9);
  c.sync_enabled = true;
  EXPECT_NEAR(worst_case_bus_load(c, 1000.0, 1e6).bits_per_cycle, expected + 55, 1e-9);
  c.sync_enabled = false;
  const BusLoad slow = worst_case_bus_load(c, 500.0, 500e3);
  const double expected_slow = 540 + 85 * 154 / 256.0 + 3 * 65 / 50.0 + 3 * 135 / 50.0;
  EXPECT_NEAR(slow.bits_per_cycle, expected_slow, 1e-9);
  EXPECT_NEAR(slow.load_percent, expected_slow * 500 / 500e3 * 100, 1e-9);
  c.joint_sensor_period_cycles = 10;
  c.emcy_inhibit_ms = 10;
  EXPECT_NEAR(worst_case_bus_load(c, 1000.0, 1e6).bits_per_cycle,
              540 + 85 * 78 / 256.0 + 3 * 65 / 100.0 + 3 * 135 / 10.0, 1e-9);
}

TEST(BusLoad, ShippedBoardsStayWithinTheBudgetAt1kHzOn1Mbit) {
  for (const char* board : {"llrr-controller", "vcan-bench"}) {
    const CanConfig c = load_can_config(kRoot + "/boards/" + board + "/can.yaml");
    const BusLoad l = worst_case_bus_load(c, 1000.0, 1e6);
    EXPECT_LE(l.load_percent, kBusLoadBudgetPercent) << board;
  }
}

// llrr-canload on each shipped board: 59.7 %, the figure worked out by hand from the frame
// lengths and the boards' rates, and the joint-sensor line it is made of.
TEST(CanLoadTool, ShippedBoardsReportTheHandComputedWorstCase) {
  const double bits = 135 + 3 * 135 + 85 * joint_sensor_frames_per_cycle_by_hand(5) + 3 * 65 / 100.0 + 3 * 135 / 100.0;
  for (const char* board : {"llrr-controller", "vcan-bench"}) {
    const llrr::test::CommandResult r =
        llrr::test::run_command(kBin + "/llrr-canload --check --json --board " + kRoot + "/boards/" + board + "/can.yaml");
    ASSERT_EQ(r.exit_code, 0) << board << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_NEAR(j.at("bits_per_cycle").get<double>(), bits, 1e-9) << board;
    EXPECT_NEAR(j.at("load_percent").get<double>(), bits / 10.0, 1e-9) << board;
    EXPECT_LE(j.at("load_percent").get<double>(), 60.0) << board;
    bool seen = false;
    for (const auto& f : j.at("frames")) {
      if (f.at("name") != "joint_sensor") continue;
      seen = true;
      EXPECT_EQ(f.at("payload_bytes"), 3);
      EXPECT_EQ(f.at("frame_bits"), 85);
      EXPECT_NEAR(f.at("frames_per_cycle").get<double>(), 154 / 256.0, 1e-12);
    }
    EXPECT_TRUE(seen) << r.out;
  }
  const llrr::test::CommandResult text =
      llrr::test::run_command(kBin + "/llrr-canload --board " + kRoot + "/boards/llrr-controller/can.yaml");
  EXPECT_NE(text.out.find("load_percent 59.71 (budget 60 %)"), std::string::npos) << text.out;
  EXPECT_NE(text.out.find("joint_sensor"), std::string::npos) << text.out;
}

std::string run(const std::string& cmd, int& rc) {
  const llrr::test::CommandResult r = llrr::test::run_command(cmd);
  rc = r.exit_code;
  return r.out;
}

TEST(CanLoadTool, JsonAgreesWithTheLibraryAndHonoursRateAndBitrate) {
  const std::string board = kRoot + "/boards/llrr-controller/can.yaml";
  int rc = -1;
  auto j = nlohmann::json::parse(run(kBin + "/llrr-canload --board " + board + " --json", rc));
  EXPECT_EQ(rc, 0);
  const CanConfig c = load_can_config(board);
  EXPECT_NEAR(j.at("bits_per_cycle").get<double>(), worst_case_bus_load(c, 1000, 1e6).bits_per_cycle, 1e-9);
  EXPECT_NEAR(j.at("load_percent").get<double>(), worst_case_bus_load(c, 1000, 1e6).load_percent, 1e-9);
  j = nlohmann::json::parse(
      run(kBin + "/llrr-canload --board " + board + " --rate-hz 500 --bitrate 500000 --json", rc));
  EXPECT_EQ(rc, 0);
  const double slow = 540 + 85 * 154 / 256.0 + 3 * 65 / 50.0 + 3 * 135 / 50.0;
  EXPECT_NEAR(j.at("bits_per_cycle").get<double>(), slow, 1e-9);
  EXPECT_NEAR(j.at("load_percent").get<double>(), slow * 500 / 500e3 * 100, 1e-9);
}

TEST(CanLoadTool, TextNamesTheFigures) {
  int rc = -1;
  const std::string out = run(kBin + "/llrr-canload --board " + kRoot + "/boards/vcan-bench/can.yaml", rc);
  EXPECT_EQ(rc, 0);
  EXPECT_NE(out.find("bits_per_cycle"), std::string::npos) << out;
  EXPECT_NE(out.find("load_percent"), std::string::npos) << out;
}

TEST(CanLoadTool, RejectsABadBoard) {
  const llrr::test::CommandResult r = llrr::test::run_command(kBin + "/llrr-canload --board /nonexistent/can.yaml");
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("/nonexistent/can.yaml"), std::string::npos) << r.err;
}

// The 5404 % of the hostile-input run: a shipped board at --rate-hz 100000 (the top of the
// allowed range), which exited 0 without a word.
TEST(CanLoadTool, OverTheBudgetWarnsAndFailsWithCheck) {
  const std::string board = kRoot + "/boards/llrr-controller/can.yaml";
  const std::string cmd = kBin + "/llrr-canload --board " + board + " --rate-hz 100000";
  const double expected = worst_case_bus_load(load_can_config(board), 100000, 1e6).load_percent;
  ASSERT_GT(expected, kBusLoadBudgetPercent);

  const llrr::test::CommandResult plain = llrr::test::run_command(cmd);
  EXPECT_EQ(plain.exit_code, 0) << "without --check over budget is a warning";
  char figure[64];
  std::snprintf(figure, sizeof figure, "%.2f %% is over the 60 %% budget", expected);
  EXPECT_NE(plain.err.find(std::string("llrr-canload: warning: worst-case load ") + figure), std::string::npos)
      << plain.err;

  const llrr::test::CommandResult checked = llrr::test::run_command(cmd + " --check --json");
  EXPECT_EQ(checked.exit_code, 1);
  EXPECT_NE(checked.err.find("llrr-canload: error: worst-case load"), std::string::npos) << checked.err;
  const auto j = nlohmann::json::parse(checked.out);
  EXPECT_NEAR(j.at("load_percent").get<double>(), expected, 1e-9);
  EXPECT_EQ(j.at("over_budget"), true);
  EXPECT_EQ(j.at("budget_percent"), kBusLoadBudgetPercent);

  // Within the budget --check passes silently.
  const llrr::test::CommandResult ok = llrr::test::run_command(kBin + "/llrr-canload --check --board " + board);
  EXPECT_EQ(ok.exit_code, 0);
  EXPECT_TRUE(ok.err.empty()) << ok.err;
}

// The same through the board file: a can.yaml with the lowest bit rate it allows.
TEST(CanLoadTool, ATinyBitrateInTheBoardIsOverTheBudget) {
  const auto dir = std::filesystem::temp_directory_path() / ("llrr_canload_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "can.yaml") << "bitrate_bps: 10000\n";
  const CanConfig c = load_can_config((dir / "can.yaml").string());
  const double expected = worst_case_bus_load(c, 1000, 10000).load_percent;
  const llrr::test::CommandResult r =
      llrr::test::run_command(kBin + "/llrr-canload --check --json --board " + (dir / "can.yaml").string());
  EXPECT_EQ(r.exit_code, 1) << r.err;
  EXPECT_NEAR(nlohmann::json::parse(r.out).at("load_percent").get<double>(), expected, 1e-9);
  EXPECT_GT(expected, 100.0);
  EXPECT_NE(r.err.find("over the 60 % budget at 1000 Hz, 10000 bit/s"), std::string::npos) << r.err;
  std::filesystem::remove_all(dir);
}

// Every bad argument is exit 2, never CLI11's 105/106/109; the message says what is wrong.
TEST(CanLoadTool, BadArgumentsAreExitTwoWithTheirMessage) {
  const std::string board = " --board " + kRoot + "/boards/llrr-controller/can.yaml";
  const std::pair<std::string, std::string> cases[] = {
      {board + " --rate-hz nan", "--rate-hz: 'nan' is not a finite number"},
      {board + " --rate-hz abc", "--rate-hz: 'abc' is not a number"},
      {board + " --rate-hz 0", "--rate-hz: '0' is not in [1, 100000]"},
      {board + " --bitrate inf", "--bitrate: 'inf' is not a finite number"},
      {board + " --frobnicate", "--frobnicate"},
      {"", "--board is required"},
      {" --board ''", "--board: must not be empty"},
  };
  for (const auto& [args, needle] : cases) {
    const llrr::test::CommandResult r = llrr::test::run_command(kBin + "/llrr-canload" + args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\n" << r.err;
    EXPECT_TRUE(r.out.empty()) << args;
  }
  const llrr::test::CommandResult help = llrr::test::run_command(kBin + "/llrr-canload --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("Exit codes:"), std::string::npos);
  EXPECT_NE(help.out.find("1  --check and the worst case is over the budget"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace llrr::hal
