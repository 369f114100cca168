// llrr-controller, the robot program, runs a session on the SocketCAN bench (vcan0, the drive
// emulator in a thread), and leaves the same record as llrr-firmware does for the same run:
// summary.json with the same keys at every level, telemetry.csv with the same columns. Both
// run in virtual time (--no-realtime for llrr-controller): the VM cannot pace 1 kHz on the
// monotonic clock (hal/socketcan/README.md).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <nlohmann/json.hpp>

#include "tests/support/run_command.h"
#include "tests/vcan/bench/bench_support.h"

namespace llrr {
namespace {

const std::string kOutRoot = LLRR_BIN_DIR "/../tests/vcan/controller-session";

// Every key path of a JSON document ("can.round_trip.p50_us", "drives[].serial"...).
void key_paths(const nlohmann::json& j, const std::string& at, std::set<std::string>& out) {
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it) {
      const std::string p = at.empty() ? it.key() : at + "." + it.key();
      out.insert(p);
      key_paths(it.value(), p, out);
    }
  } else if (j.is_array()) {
    for (const auto& e : j) key_paths(e, at + "[]", out);
  }
}

struct BenchRun {
  test::CommandResult command;
  nlohmann::json summary;
  std::string csv_header;
  std::size_t csv_rows = 0;
  std::size_t commands_received = 0;  // COMMAND frames the emulated drives received
};

BenchRun run_on_the_bench(const std::string& program, const std::string& extra, const std::string& dir) {
  std::filesystem::remove_all(dir);
  BenchRun run;
  bench::EmulatorThread emu(bench::bench_emulator_config());
  run.command = test::run_command(std::string(LLRR_BIN_DIR) + "/" + program + " --board " + bench::kBenchBoard +
                                  " --exercise cpm-knee --duration 2 --out " + dir + " " + extra);
  emu.stop();
  run.commands_received = emu.drives().commands().size();
  std::ifstream s(dir + "/summary.json");
  if (s) run.summary = nlohmann::json::parse(s, nullptr, false);
  std::ifstream csv(dir + "/telemetry.csv");
  std::string line;
  if (std::getline(csv, run.csv_header)) {
    while (std::getline(csv, line)) ++run.csv_rows;
  }
  return run;
}

TEST(ControllerSession, RunsOnTheBenchAndRecordsWhatLlrrFirmwareRecords) {
  const BenchRun robot = run_on_the_bench("llrr-controller", "--no-realtime", kOutRoot + "/controller");
  const BenchRun host = run_on_the_bench("llrr-firmware", "--no-plots", kOutRoot + "/firmware");
  ASSERT_EQ(robot.command.exit_code, 0) << robot.command.out << robot.command.err;
  ASSERT_EQ(host.command.exit_code, 0) << host.command.out << host.command.err;
  ASSERT_TRUE(robot.summary.is_object()) << "no readable summary.json from llrr-controller";
  ASSERT_TRUE(host.summary.is_object()) << "no readable summary.json from llrr-firmware";

  // The session really ran on the drives: 2 s at the board's 1 kHz, every cycle one COMMAND
  // frame, and the backend counted what the drives received (plus the 3 NMT frames and the
  // start-up's 12 SDO requests, as in can_session_test).
  EXPECT_EQ(robot.summary["backend"], "socketcan");
  EXPECT_EQ(robot.summary["end"], "completed");
  EXPECT_EQ(robot.summary["exercise"], "cpm-knee");
  EXPECT_EQ(robot.summary["realtime"], false);
  const auto cycles = robot.summary["cycles"].get<std::uint64_t>();
  EXPECT_GE(cycles, 2000u);
  EXPECT_GT(robot.commands_received, 1900u);
  EXPECT_EQ(robot.summary["can"]["tx_frames"].get<std::uint64_t>(), robot.commands_received + 15);
  EXPECT_EQ(robot.csv_rows, cycles) << "one telemetry row per cycle";
  EXPECT_EQ(robot.summary["referencing"]["method"], host.summary["referencing"]["method"]);

  std::set<std::string> robot_keys, host_keys;
  key_paths(robot.summary, "", robot_keys);
  key_paths(host.summary, "", host_keys);
  EXPECT_FALSE(robot_keys.empty());
  EXPECT_EQ(robot_keys, host_keys);
  EXPECT_FALSE(robot.csv_header.empty());
  EXPECT_EQ(robot.csv_header, host.csv_header);
}

}  // namespace
}  // namespace llrr
