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
  EXPECT_EQ(hip["status_sto"], 0);
  EXPECT_EQ(hip["status_motor_power"], 0);
  EXPECT_EQ(hip.size(), 15u);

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

// tests/can/data/joint_sensor.log, values worked out by hand from PROTOCOL.md.
TEST(CanDecode, JointSensorFramesAndTheStoAndMotorPowerBits) {
  const std::string log = kRoot + "/tests/can/data/joint_sensor.log";
  const llrr::test::CommandResult r = run("--json " + log);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto frames = json_lines(r.out);
  ASSERT_EQ(frames.size(), 8u);

  // 181#E80300 DC05 13 00 0A: ready + enabled + motor power, STO closed.
  const auto& hip = frames[1]["signals"];
  EXPECT_EQ(frames[1]["frame"], "FEEDBACK_HIP");
  EXPECT_EQ(hip["status_ready"], 1);
  EXPECT_EQ(hip["status_enabled"], 1);
  EXPECT_EQ(hip["status_fault"], 0);
  EXPECT_EQ(hip["status_sto"], 0);
  EXPECT_EQ(hip["status_motor_power"], 1);

  // 281#FF7F 0A: 0x7FFF = angle 16383 (all 14 bits), sensor ok (bit 14), sequence 10.
  EXPECT_EQ(frames[2]["frame"], "JOINT_SENSOR_HIP");
  EXPECT_EQ(frames[2]["id"], 0x281);
  const auto& js = frames[2]["signals"];
  EXPECT_EQ(js["joint_angle_raw"], 16383);
  EXPECT_EQ(js["joint_sensor_ok"], 1);
  EXPECT_EQ(js["sequence"], 10);
  EXPECT_EQ(js.size(), 3u);

  // 182#FEFFFF 0000 08 00 0A: the e-stop (STO open) on a drive without motor power.
  const auto& knee = frames[3]["signals"];
  EXPECT_EQ(frames[3]["frame"], "FEEDBACK_KNEE");
  EXPECT_EQ(knee["status_sto"], 1);
  EXPECT_EQ(knee["status_motor_power"], 0);
  EXPECT_EQ(knee["status_ready"], 0);

  // 283#0020 0B: 0x2000 = angle 8192 (half a revolution), sensor not ok, sequence 11.
  EXPECT_EQ(frames[4]["frame"], "JOINT_SENSOR_ANKLE");
  EXPECT_EQ(frames[4]["signals"]["joint_angle_raw"], 8192);
  EXPECT_EQ(frames[4]["signals"]["joint_sensor_ok"], 0);
  EXPECT_EQ(frames[4]["signals"]["sequence"], 11);

  // Bit 15 of the joint sensor, a 2-byte joint-sensor frame, status bit 45: never trusted.
  EXPECT_EQ(frames[5]["undecodable"], "reserved bits set");
  EXPECT_EQ(frames[5]["data"], "34920B");
  EXPECT_EQ(frames[6]["undecodable"], "bad length");
  EXPECT_EQ(frames[7]["undecodable"], "reserved bits set");
  EXPECT_NE(r.err.find("JOINT_SENSOR_HIP 1"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("undecodable 3"), std::string::npos) << r.err;

  const llrr::test::CommandResult text = run(log);
  ASSERT_EQ(text.exit_code, 0) << text.err;
  EXPECT_NE(text.out.find("vcan0 281 JOINT_SENSOR_HIP joint_angle_raw=16383 counts joint_sensor_ok=1 sequence=10\n"),
            std::string::npos)
      << text.out;
  EXPECT_NE(text.out.find("status_fault=0 status_sto=1 status_motor_power=0 fault_overcurrent=0"), std::string::npos)
      << text.out;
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

bool ascii_only(const std::string& s) {
  for (const char c : s) {
    if (static_cast<unsigned char>(c) >= 0x80) return false;
  }
  return true;
}

// Interface names are bytes: "(…) v\xff 701#05" aborted with nlohmann's type_error 316.
TEST(CanDecode, InvalidUtf8GivesValidJsonOrAMalformedLine) {
  const std::string corpus = kRoot + "/tests/fuzz/corpus/candump_parser/invalid_utf8.log";
  const llrr::test::CommandResult r = run("--json " + corpus);
  EXPECT_EQ(r.exit_code, 1) << "the corpus has malformed lines too: " << r.err;
  EXPECT_TRUE(ascii_only(r.out)) << "JSON output is ASCII, escapes included";
  std::vector<nlohmann::json> frames;
  ASSERT_NO_THROW(frames = json_lines(r.out)) << r.out;  // nlohmann's parser rejects invalid UTF-8
  std::ifstream in(corpus, std::ios::binary);
  std::size_t lines = 0;
  for (std::string l; std::getline(in, l);) ++lines;
  std::size_t reported = 0;
  for (std::size_t i = 1; i <= lines; ++i) reported += r.err.find(corpus + ":" + std::to_string(i) + ": malformed") != std::string::npos;
  EXPECT_EQ(frames.size() + reported, lines) << "each line is a frame or a reported malformed line\n" << r.err;

  const std::string replacement = "\xEF\xBF\xBD";  // U+FFFD, as the JSON escape \ufffd reads back
  ASSERT_GE(frames.size(), 8u);
  EXPECT_EQ(frames[0]["iface"], "v" + replacement);
  EXPECT_EQ(frames[0]["frame"], "HEARTBEAT_HIP");
  EXPECT_EQ(frames[0]["signals"]["nmt_state"], 5);
  EXPECT_NE(r.out.find(R"("iface":"v\ufffd")"), std::string::npos) << r.out;
  EXPECT_EQ(frames[6]["iface"], "v\xC3\xA4n0") << "valid UTF-8 survives (as \\u00e4)";
  EXPECT_EQ(frames[7]["iface"], "v\x01\x7F");
  EXPECT_NE(r.err.find(corpus + ":9: malformed: NUL byte in the interface name"), std::string::npos) << r.err;
}

TEST(CanDecode, ADirectoryOrADeviceIsRefusedWithItsPath) {
  const fs::path dir = fs::temp_directory_path() / ("llrr_candecode_dir_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const llrr::test::CommandResult d = run("--json " + dir.string());
  EXPECT_EQ(d.exit_code, 2);
  EXPECT_NE(d.err.find(dir.string() + ": is a directory"), std::string::npos) << d.err;
  EXPECT_TRUE(d.out.empty());
  const llrr::test::CommandResult z = run("--json /dev/zero");
  EXPECT_EQ(z.exit_code, 2);
  EXPECT_NE(z.err.find("/dev/zero: is a character device"), std::string::npos) << z.err;
  const llrr::test::CommandResult missing = run((dir / "none.log").string());
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find((dir / "none.log").string()), std::string::npos) << missing.err;
  fs::remove_all(dir);
}

// A line past the bound is reported and skipped to its end; the next line still decodes.
TEST(CanDecode, AnOverlongLineIsMalformedAndTheNextOneDecodes) {
  const fs::path log = fs::temp_directory_path() / ("llrr_candecode_long_" + std::to_string(::getpid()) + ".log");
  {
    std::ofstream out(log, std::ios::binary);
    out << "(1.0) vcan0 701#05\n" << std::string(8192, 'x') << "\n" << std::string(8193, 'x') << "\n"
        << std::string(100000, '\0') << "\n(2.0) vcan0 702#05\n";
  }
  const llrr::test::CommandResult r = run("--json " + log.string());
  EXPECT_EQ(r.exit_code, 1);
  const auto frames = json_lines(r.out);
  ASSERT_EQ(frames.size(), 2u) << r.err;
  EXPECT_EQ(frames[1]["frame"], "HEARTBEAT_KNEE");
  // Line 2 is exactly at the bound: parsed (and malformed for its content, not its length).
  EXPECT_NE(r.err.find(log.string() + ":2: malformed: expected '('"), std::string::npos) << r.err.substr(0, 300);
  for (int line : {3, 4}) {
    EXPECT_NE(r.err.find(log.string() + ":" + std::to_string(line) + ": malformed: line longer than 8192 bytes"),
              std::string::npos)
        << line;
  }
  EXPECT_NE(r.err.find("malformed lines 3"), std::string::npos);
  fs::remove(log);
}

// stdin may be any stream; /dev/zero there never ends a line. It must be reported at once
// and not buffered: the process's peak memory stays small while it reads.
TEST(CanDecode, DevZeroOnStdinIsReportedWithBoundedMemory) {
  const std::string script = "{ " + kTool + " < /dev/zero & pid=$!; sleep 2; grep VmHWM /proc/$pid/status; "
                             "kill $pid; wait $pid; }";
  const llrr::test::CommandResult r = llrr::test::run_command(script);
  EXPECT_NE(r.err.find("<stdin>:1: malformed: line longer than 8192 bytes"), std::string::npos) << r.err;
  long kb = -1;
  ASSERT_EQ(std::sscanf(r.out.c_str(), "VmHWM: %ld kB", &kb), 1) << r.out;
  // After 2 s of reading (GB/s from /dev/zero) an unbounded line would be gigabytes.
  EXPECT_LT(kb, 200 * 1024) << "peak resident memory " << kb << " kB";
}

TEST(CanDecode, ExitCodesAreTheDocumentedOnes) {
  const llrr::test::CommandResult help = run("--help");
  EXPECT_EQ(help.exit_code, 0);
  for (const char* line : {"Exit codes:", "0  every line decoded", "1  some lines were malformed", "2  bad arguments"}) {
    EXPECT_NE(help.out.find(line), std::string::npos) << line << "\n" << help.out;
  }
  // CLI11 would return 109 (extras) and 105 (validation) here.
  const llrr::test::CommandResult extra = run("--frobnicate " + kSample);
  EXPECT_EQ(extra.exit_code, 2);
  EXPECT_NE(extra.err.find("--frobnicate"), std::string::npos) << extra.err;
  const llrr::test::CommandResult two = run(kSample + " " + kSample);
  EXPECT_EQ(two.exit_code, 2) << two.err;
  const llrr::test::CommandResult empty_board = run("--board '' " + kSample);
  EXPECT_EQ(empty_board.exit_code, 2);
  EXPECT_NE(empty_board.err.find("--board: must not be empty"), std::string::npos) << empty_board.err;
}

}  // namespace
#include "tests/support/run_command.h"
