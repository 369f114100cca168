// Worst-case bus load: the stuffing formula against hand-computed lengths, the per-cycle sum
// for a hand-worked configuration, the 60 % budget of the shipped boards, and llrr-canload.
#include <gtest/gtest.h>

#include <cstdio>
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

TEST(BusLoad, PerCycleSumForAHandWorkedConfig) {
  CanConfig c;  // heartbeat 100 ms, EMCY inhibit 10 ms, no SYNC
  const BusLoad l = worst_case_bus_load(c, 1000.0, 1e6);
  // command 135 + 3 feedback 405 + 3 heartbeats of 65 bits per 100 cycles
  // + 3 EMCYs of 135 bits per 10 cycles.
  const double expected = 135 + 405 + 3 * 65 / 100.0 + 3 * 135 / 10.0;
  EXPECT_NEAR(l.bits_per_cycle, expected, 1e-9);
  EXPECT_NEAR(l.load_percent, expected * 1000 / 1e6 * 100, 1e-9);
  c.sync_enabled = true;
  EXPECT_NEAR(worst_case_bus_load(c, 1000.0, 1e6).bits_per_cycle, expected + 55, 1e-9);
  c.sync_enabled = false;
  const BusLoad slow = worst_case_bus_load(c, 500.0, 500e3);
  const double expected_slow = 540 + 3 * 65 / 50.0 + 3 * 135 / 5.0;
  EXPECT_NEAR(slow.bits_per_cycle, expected_slow, 1e-9);
  EXPECT_NEAR(slow.load_percent, expected_slow * 500 / 500e3 * 100, 1e-9);
}

TEST(BusLoad, ShippedBoardsStayWithinTheBudgetAt1kHzOn1Mbit) {
  for (const char* board : {"llrr-controller", "vcan-bench"}) {
    const CanConfig c = load_can_config(kRoot + "/boards/" + board + "/can.yaml");
    const BusLoad l = worst_case_bus_load(c, 1000.0, 1e6);
    EXPECT_LE(l.load_percent, kBusLoadBudgetPercent) << board;
  }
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
  EXPECT_NEAR(j.at("bits_per_cycle").get<double>(), 540 + 3 * 65 / 50.0 + 3 * 135 / 5.0, 1e-9);
  EXPECT_NEAR(j.at("load_percent").get<double>(), (540 + 3 * 65 / 50.0 + 3 * 135 / 5.0) * 500 / 500e3 * 100, 1e-9);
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

}  // namespace
}  // namespace llrr::hal
