// llrr-candecode on committed logs: decoded values (worked out by hand from PROTOCOL.md),
// undecodable frames reported with their reason, malformed lines reported by number.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "tests/support/run_command.h"

namespace {

namespace fs = std::filesystem;
const std::string kRoot = LLRR_SOURCE_DIR;
const std::string kTool = std::string(LLRR_BIN_DIR) + "/llrr-candecode";
const std::string kSample = kRoot + "/tests/can/data/sample.log";

llrr::test::CommandResult run(const std::string& args) { return llrr::test::run_command(kTool + " " + args); }

std::vector<nlohmann::json> json_lines(const std::string& out) {
  std::vector<nlohmann::json> v;
  std::istringstream in(out);
  for (std::string line; std::getline(in, line);) v.push_back(nlohmann::json::parse(line));
  return v;
}

std::set<std::string> keys(const nlohmann::json& j) {
  std::set<std::string> k;
  for (auto it = j.begin(); it != j.end(); ++it) k.insert(it.key());
  return k;
}

TEST(CanDecode, JsonFramesOfTheSampleLog) {
  const llrr::test::CommandResult r = run("--json " + kSample);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto frames = json_lines(r.out);
  ASSERT_EQ(frames.size(), 16u) << "every frame is reported, decodable or not";
  const std::set<std::string> exact{"t", "iface", "id", "frame", "signals"};
  for (const auto& f : frames) {
    if (!f["frame"].is_null()) {
      EXPECT_EQ(keys(f), exact) << f.dump();
    }
    EXPECT_EQ(f["iface"], "vcan0");
  }

  EXPECT_EQ(frames[0]["frame"], "NMT");
  EXPECT_EQ(frames[0]["signals"]["command"], 1);
  EXPECT_EQ(frames[0]["signals"]["node_id"], 0);
  EXPECT_DOUBLE_EQ(frames[0]["t"].get<double>(), 1700000000.0);

  EXPECT_EQ(frames[1]["frame"], "HEARTBEAT_HIP");
  EXPECT_EQ(frames[1]["id"], 0x701);
  EXPECT_EQ(frames[1]["signals"]["nmt_state"], 5);

  // 200#FF7F 0180 0040 05 2A: duties 32767, -32767, 16384 (/32767); enable hip + ankle; seq 42.
  const auto& c = frames[2];
  EXPECT_EQ(c["frame"], "COMMAND");
  EXPECT_DOUBLE_EQ(c["t"].get<double>(), 1700000000.001);
  EXPECT_NEAR(c["signals"]["duty_hip"].get<double>(), 1.0, 1e-7);
  EXPECT_NEAR(c["signals"]["duty_knee"].get<double>(), -1.0, 1e-7);
  EXPECT_NEAR(c["signals"]["duty_ankle"].get<double>(), 16384.0 / 32767.0, 1e-7);
  EXPECT_EQ(c["signals"]["enable_hip"], 1);
  EXPECT_EQ(c["signals"]["enable_knee"], 0);
  EXPECT_EQ(c["signals"]["enable_ankle"], 1);
  EXPECT_EQ(c["signals"]["sequence"], 42);
  EXPECT_EQ(c["signals"].size(), 7u);

  // 181#E80300 DC05 03 00 2A: 1000 counts, 1.500 A, ready + enabled, no faults.
  const auto& hip = frames[3]["signals"];
  EXPECT_EQ(frames[3]["frame"], "FEEDBACK_HIP");
  EXPECT_EQ(hip["encoder_counts"], 1000);
  EXPECT_NEAR(hip["current"].get<double>(), 1.5, 1e-6);
  EXPECT_EQ(hip["status_ready"], 1);
  EXPECT_EQ(hip["status_enabled"], 1);
  EXPECT_EQ(hip["status_fault"], 0);
  EXPECT_EQ(hip["fault_overcurrent"], 0);
  EXPECT_EQ(hip["sequence"], 42);
  EXPECT_EQ(hip.size(), 13u);

  // 182#FEFFFF 2EFB 07 11 2A: -2 counts, -1.234 A, fault with overcurrent + encoder.
  const auto& knee = frames[4]["signals"];
  EXPECT_EQ(frames[4]["frame"], "FEEDBACK_KNEE");
  EXPECT_EQ(knee["encoder_counts"], -2);
  EXPECT_NEAR(knee["current"].get<double>(), -1.234, 1e-6);
  EXPECT_EQ(knee["status_fault"], 1);
  EXPECT_EQ(knee["fault_overcurrent"], 1);
  EXPECT_EQ(knee["fault_encoder"], 1);
  EXPECT_EQ(knee["fault_overtemperature"], 0);

  // 183#000080 0000 01 00 2A: the most negative 24-bit count.
  EXPECT_EQ(frames[5]["frame"], "FEEDBACK_ANKLE");
  EXPECT_EQ(frames[5]["signals"]["encoder_counts"], -8388608);
  EXPECT_EQ(frames[5]["signals"]["status_ready"], 1);

  // 083#1023 03 02 01 000000: EMCY 0x2310 over-current of the ankle.
  const auto& e = frames[6];
  EXPECT_EQ(e["frame"], "EMCY_ANKLE");
  EXPECT_EQ(e["signals"]["error_code"], 0x2310);
  EXPECT_EQ(e["signals"]["error_register"], 3);
  EXPECT_EQ(e["signals"]["joint"], 2);
  EXPECT_EQ(e["signals"]["fault_overcurrent"], 1);

  const std::vector<std::pair<std::size_t, std::string>> undecodable{
      {7, "unknown id"},        {8, "bad length"},           {9, "out of range"},
      {10, "reserved bits set"}, {11, "remote frame (unsupported)"}, {12, "CAN FD frame (unsupported)"},
      {14, "29-bit id (unsupported)"}};
  for (const auto& [i, why] : undecodable) {
    EXPECT_TRUE(frames[i]["frame"].is_null()) << i;
    EXPECT_EQ(frames[i]["undecodable"], why) << i;
    EXPECT_TRUE(frames[i]["signals"].empty()) << i;
  }
  EXPECT_EQ(frames[7]["id"], 0x123);
  EXPECT_EQ(frames[7]["data"], "1122");

  // 20000044#00 04 ...: controller problem (RX warning) and bus-off.
  const auto& err = frames[13];
  EXPECT_EQ(err["frame"], "ERROR_FRAME");
  EXPECT_EQ(err["id"], 0x20000044);
  EXPECT_EQ(err["signals"]["controller"], 1);
  EXPECT_EQ(err["signals"]["controller_rx_warning"], 1);
  EXPECT_EQ(err["signals"]["bus_off"], 1);
  EXPECT_EQ(err["signals"].size(), 3u);

  EXPECT_EQ(frames[15]["signals"]["command"], 2);

  EXPECT_NE(r.err.find("16 frames"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("NMT 2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("undecodable 7"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("malformed lines 0"), std::string::npos) << r.err;
}

TEST(CanDecode, TextOutputAndStdin) {
  const llrr::test::CommandResult r = run("- < " + kSample);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("1700000000.001200 vcan0 181 FEEDBACK_HIP encoder_counts=1000 counts current=1.5 A"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("123 UNDECODABLE (unknown id) data=1122"), std::string::npos) << r.out;
}

TEST(CanDecode, MalformedLinesAreReportedWithTheirNumbers) {
  const std::string log = kRoot + "/tests/can/data/malformed.log";
  const llrr::test::CommandResult r = run("--json " + log);
  EXPECT_EQ(r.exit_code, 1) << "exit status 1 when lines were malformed";
  EXPECT_EQ(json_lines(r.out).size(), 2u);
  for (int line : {2, 3, 4, 6, 8}) {
    EXPECT_NE(r.err.find(log + ":" + std::to_string(line) + ": malformed"), std::string::npos) << line << r.err;
  }
  for (int line : {1, 5, 7}) {
    EXPECT_EQ(r.err.find(log + ":" + std::to_string(line) + ":"), std::string::npos) << line << r.err;
  }
  EXPECT_NE(r.err.find("malformed lines 5"), std::string::npos) << r.err;
}

TEST(CanDecode, BoardFileSetsTheIds) {
  const fs::path dir = fs::temp_directory_path() / ("llrr_candecode_board_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "can.yaml") << "drives:\n  hip: {node_id: 5}\n";
  std::ofstream(dir / "board.yaml") << "backend:\n  socketcan:\n    can: can.yaml\n";
  std::ofstream(dir / "x.log") << "(1.0) vcan0 185#E80300DC0503002A\n(2.0) vcan0 181#E80300DC0503002A\n";
  for (const char* board : {"can.yaml", "board.yaml"}) {
    const llrr::test::CommandResult r = run("--json --board " + (dir / board).string() + " " + (dir / "x.log").string());
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto frames = json_lines(r.out);
    ASSERT_EQ(frames.size(), 2u);
    EXPECT_EQ(frames[0]["frame"], "FEEDBACK_HIP") << board;
    EXPECT_EQ(frames[1]["undecodable"], "unknown id") << board;
  }
  const llrr::test::CommandResult bad = run("--board " + (dir / "missing.yaml").string() + " " + (dir / "x.log").string());
  EXPECT_EQ(bad.exit_code, 2);
  fs::remove_all(dir);
}

}  // namespace
#include "tests/support/run_command.h"
