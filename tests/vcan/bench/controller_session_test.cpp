// llrr-controller, the robot program, runs a session on the SocketCAN bench (vcan0, the drive
// emulator in a thread), and leaves the same record as llrr-firmware does for the same run:
// summary.json with the same keys at every level, telemetry.csv with the same columns. And on
// a robot without joint sensors it homes the drives against their end stops over the bus, to
// within the homing's independent bound of the emulator's true angles. All in virtual time
// (--no-realtime): the VM cannot pace 1 kHz on the monotonic clock (hal/socketcan/README.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <numbers>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "firmware/config/board_config.h"
#include "hal/types.h"
#include "tests/closed_loop/homing/homing_bounds.h"
#include "tests/support/run_command.h"
#include "tests/vcan/bench/bench_support.h"

namespace llrr {
namespace {

const std::string kOutRoot = LLRR_BIN_DIR "/../tests/vcan/controller-session";
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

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

// telemetry.csv's estimated joint angles (q1_rad, q2_rad, q3_rad), one row per cycle.
std::vector<std::array<double, 3>> estimated_q_rad(const std::string& csv_path) {
  std::ifstream in(csv_path);
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  {
    std::stringstream h(line);
    for (std::string n; std::getline(h, n, ',');) names.push_back(n);
  }
  std::array<std::size_t, 3> col{};
  for (std::size_t j = 0; j < 3; ++j) {
    std::string name = "q";  // built in steps: GCC 12's -Wrestrict misfires on "q" + to_string(..) + "_rad"
    name += std::to_string(j + 1);
    name += "_rad";
    const auto it = std::find(names.begin(), names.end(), name);
    EXPECT_NE(it, names.end()) << "no q" << j + 1 << "_rad in " << csv_path;
    col[j] = static_cast<std::size_t>(it - names.begin());
  }
  std::vector<std::array<double, 3>> rows;
  while (std::getline(in, line)) {
    std::vector<std::string> f;
    std::stringstream s(line);
    for (std::string v; std::getline(s, v, ',');) f.push_back(v);
    std::array<double, 3> q{};
    for (std::size_t j = 0; j < 3; ++j) q[j] = col[j] < f.size() ? std::stod(f[col[j]]) : std::nan("");
    rows.push_back(q);
  }
  return rows;
}

TEST(ControllerSession, HomesARobotWithoutJointSensorsOverCan) {
  const std::string dir = kOutRoot + "/homing";
  std::filesystem::remove_all(dir);
  const std::string board = bench::homing_bench_board(dir + "/board");
  tools::EmulatorConfig ec = tools::emulator_config_from_board(board);
  ec.command_timeout_ns = 2'000'000'000;  // virtual time: no wall-clock cadence (bench_support.h)
  ASSERT_TRUE(tools::board_plant_mismatches(board, ec).empty());
  const auto bounds = homing_test::joint_bounds(firmware::load_board_config(board));

  bench::EmulatorThread emu(ec);
  const auto run = test::run_command(std::string(LLRR_BIN_DIR) + "/llrr-controller --board " + board +
                                     " --home --exercise cpm-knee --duration 2 --no-realtime --out " + dir + "/out");
  emu.stop();
  ASSERT_EQ(run.exit_code, 0) << run.out << run.err;
  std::ifstream s(dir + "/out/summary.json");
  const nlohmann::json summary = nlohmann::json::parse(s, nullptr, false);
  ASSERT_TRUE(summary.is_object());
  EXPECT_EQ(summary["backend"], "socketcan");
  EXPECT_EQ(summary["end"], "completed");
  EXPECT_EQ(summary["referencing"]["method"], "homing");
  EXPECT_EQ(summary["referencing"]["ok"], true);

  // Every telemetry row's read sampled the truth recorded with one command the drives answered,
  // the rows' commands being the last ones (after the homing's). Pair them from the end at the
  // shift that fits best (the stop's own frames may follow the last row), and the motor-derived
  // angles from the homed zeros must match the true ones within the homing's bound at every row.
  const auto est = estimated_q_rad(dir + "/out/telemetry.csv");
  const auto& cmds = emu.drives().commands();
  ASSERT_GT(est.size(), 2000u);
  ASSERT_GT(cmds.size(), est.size() + 1000) << "the homing's own commands come first";
  double best = std::numeric_limits<double>::infinity();
  std::array<double, 3> best_err{};
  for (std::size_t shift = 0; shift <= 10; ++shift) {
    std::array<double, 3> err{};
    for (std::size_t i = 0; i < est.size(); ++i) {
      const auto& truth = cmds[cmds.size() - 1 - shift - i].q_true_rad;
      const auto& q = est[est.size() - 1 - i];
      for (std::size_t j = 0; j < 3; ++j) err[j] = std::max(err[j], std::abs(q[j] - truth[j]));
    }
    double worst = 0.0;
    for (std::size_t j = 0; j < 3; ++j) worst = std::max(worst, err[j] / bounds[j].static_error_rad);
    if (worst < best) {
      best = worst;
      best_err = err;
    }
  }
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_LT(best_err[j], bounds[j].static_error_rad)
        << hal::kJointNames[j] << ": estimate vs truth " << best_err[j] * kDegPerRad << " deg, bound "
        << bounds[j].static_error_rad * kDegPerRad << " deg";
  }
  std::printf("homed over CAN: |estimate - truth| max %.3f / %.3f / %.3f deg (bounds %.3f / %.3f / %.3f deg)\n",
              best_err[0] * kDegPerRad, best_err[1] * kDegPerRad, best_err[2] * kDegPerRad,
              bounds[0].static_error_rad * kDegPerRad, bounds[1].static_error_rad * kDegPerRad,
              bounds[2].static_error_rad * kDegPerRad);
}

}  // namespace
}  // namespace llrr
