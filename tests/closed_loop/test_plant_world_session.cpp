// Sessions on the plant backend and its world options: summary.json's `world` and `truth`
// agree with the backend's truth accessors, --start-q-deg puts the limb where it says, and
// bad world options are refused (exit 1, a message naming the option or file, nothing moved).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>

#include "firmware/app/session.h"
#include "hal/plant/plant_hardware.h"
#include "tests/support/run_command.h"

namespace llrr::firmware {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;
const std::string kBin = std::string(LLRR_BIN_DIR) + "/llrr-firmware";
const std::string kBoard = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";
const std::string kBenchBoard = std::string(LLRR_SOURCE_DIR) + "/boards/vcan-bench/board.yaml";

std::string temp_dir(const std::string& name) {
  const auto d = std::filesystem::path(::testing::TempDir()) / ("llrr_plant_world_" + name);
  std::filesystem::remove_all(d);
  return d.string();
}

nlohmann::json summary(const std::string& dir) {
  std::ifstream in(dir + "/summary.json");
  return nlohmann::json::parse(in);
}

// The plant's true angles at power-up and after every cycle (the last one is the session's
// final state: nothing integrates the plant after the loop).
class TruthProbe final : public SessionProbe {
 public:
  void before_first_cycle(hal::PlantHardware* plant) noexcept override {
    if (plant == nullptr) return;
    for (std::size_t j = 0; j < 3; ++j) start[j] = last[j] = lo[j] = hi[j] = plant->plant().state().q_rad[static_cast<Eigen::Index>(j)];
  }
  void cycle_done(std::uint64_t, double, Supervisor&, hal::PlantHardware* plant) noexcept override {
    if (plant == nullptr) return;
    for (std::size_t j = 0; j < 3; ++j) {
      last[j] = plant->plant().state().q_rad[static_cast<Eigen::Index>(j)];
      lo[j] = std::min(lo[j], last[j]);
      hi[j] = std::max(hi[j], last[j]);
    }
  }
  std::array<double, 3> start{}, last{}, lo{}, hi{};
};

SessionOptions session(const std::string& out, TruthProbe* probe) {
  SessionOptions o;
  o.board_path = kBoard;
  o.exercise = "cpm-knee";
  o.duration_s = 3.0;
  o.out_dir = out;
  o.plots = false;
  o.keep_telemetry = false;
  o.probe = probe;
  return o;
}

TEST(PlantWorldSession, SummaryTruthIsThePlantsOwn) {
  const std::string out = temp_dir("truth");
  TruthProbe probe;
  const SessionResult r = run_session(session(out, &probe));
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
  ASSERT_TRUE(r.truth.has_value());
  const nlohmann::json j = summary(out);
  const nlohmann::json& t = j["truth"];
  for (std::size_t k = 0; k < 3; ++k) {
    // final_q_deg is the plant's state when the loop ended.
    EXPECT_DOUBLE_EQ(t["final_q_deg"][k].get<double>(), probe.last[k] * kDeg) << k;
    // The backend watches every plant step, the probe every cycle: its range holds the probe's.
    EXPECT_LE(t["min_q_deg"][k].get<double>(), probe.lo[k] * kDeg + 1e-9) << k;
    EXPECT_GE(t["max_q_deg"][k].get<double>(), probe.hi[k] * kDeg - 1e-9) << k;
    EXPECT_NEAR(t["min_q_deg"][k].get<double>(), probe.lo[k] * kDeg, 0.05) << k;
    EXPECT_NEAR(t["max_q_deg"][k].get<double>(), probe.hi[k] * kDeg, 0.05) << k;
    EXPECT_DOUBLE_EQ(t["end_stop_peak_torque_Nm"][k].get<double>(), 0.0) << k;
    EXPECT_DOUBLE_EQ(t["final_q_deg"][k].get<double>(), r.truth->final_q_deg[k]);
  }
  // cpm-knee moved the knee through tens of degrees.
  EXPECT_GT(t["max_q_deg"][1].get<double>() - t["min_q_deg"][1].get<double>(), 20.0);
  // The board's world heats the windings from the 25 degC they start at.
  ASSERT_TRUE(t["peak_winding_temp_C"].is_array());
  for (std::size_t k = 0; k < 3; ++k) EXPECT_GT(t["peak_winding_temp_C"][k].get<double>(), 25.0) << k;
}

TEST(PlantWorldSession, StartQDegPutsTheLimbThere) {
  const std::string out = temp_dir("start_q");
  TruthProbe probe;
  SessionOptions o = session(out, &probe);
  // Hip flexed 10 deg, knee 25, foot dorsiflexed 10: a pose the drives hold with the leg.
  o.start_q_deg = std::array<double, 3>{-80.0, -25.0, 100.0};
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
  // The probe first sees the plant after referencing (2 ms with the drives off and braking:
  // the leg sags by thousandths of a degree).
  EXPECT_NEAR(probe.start[0] * kDeg, -80.0, 0.05);
  EXPECT_NEAR(probe.start[1] * kDeg, -25.0, 0.05);
  EXPECT_NEAR(probe.start[2] * kDeg, 100.0, 0.05);
  // The exercise was planned from there (the knee's first reference is the measured pose).
  EXPECT_LE(r.truth->min_q_deg[1], -25.0 + 1e-9);
  EXPECT_GE(r.truth->max_q_deg[1], -25.0 - 1e-9);
}

struct CliRun {
  int exit_code = -1;
  std::string output;
};

CliRun run_cli(const std::string& args) {
  const llrr::test::CommandResult r = llrr::test::run_command(kBin + " " + args);
  return {r.exit_code, r.out + r.err};
}

void expect_cli_refusal(const std::string& args, const std::string& needle) {
  const std::string out = temp_dir("cli_" + std::to_string(std::hash<std::string>{}(args)));
  const CliRun r = run_cli(args + " --exercise cpm-knee --no-plots --out " + out);
  EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
  EXPECT_NE(r.output.find(needle), std::string::npos) << args << "\n" << r.output;
  EXPECT_FALSE(std::filesystem::exists(out + "/telemetry.csv")) << args;  // no cycle ran
}

TEST(PlantWorldSession, BadStartQDegIsRefused) {
  expect_cli_refusal("--board " + kBoard + " --start-q-deg 1,2",
                     "--start-q-deg '1,2': not three comma-separated angles; expected H,K,A");
  expect_cli_refusal("--board " + kBoard + " --start-q-deg -10,abc,90", "--start-q-deg '-10,abc,90': knee angle 'abc' is not a number");
  expect_cli_refusal("--board " + kBoard + " --start-q-deg -10,0,inf", "ankle angle 'inf' is not a finite number");
  expect_cli_refusal("--board " + kBoard + " --start-q-deg 0,-400,90", "knee angle '-400' is not within +-360 deg");
  expect_cli_refusal("--board " + kBoard + " --start-q-deg 0,0,90,1", "not three comma-separated angles");
}

TEST(PlantWorldSession, WorldOptionsNeedThePlantBackend) {
  expect_cli_refusal("--board " + kBenchBoard + " --start-q-deg 0,0,90", "--start-q-deg needs the plant backend");
}

// The shipped sim board and nominal world, rewritten for the robot alone: the world's robot
// without the patient, the board a commissioning board (its model the robot alone) that names
// that world relative to itself; incremental encoders referenced to the joint sensors, as
// shipped.
struct WorldFiles {
  std::string board, world;
};

WorldFiles robot_only_world(const std::string& dir) {
  std::filesystem::create_directories(dir);
  const std::string sim = std::string(LLRR_SOURCE_DIR) + "/boards/sim/";
  auto read = [](const std::string& path) {
    std::ifstream in(path);
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  auto replace = [](std::string& text, const std::string& from, const std::string& to) {
    const auto at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
  };
  std::string board = read(sim + "board.yaml");
  replace(board, "robot: robot.yaml", "robot: " + sim + "robot.yaml");
  replace(board, "    world: worlds/nominal.yaml", "    world: world.yaml");
  replace(board, "commissioning: false", "commissioning: true");
  std::string world = read(sim + "worlds/nominal.yaml");
  replace(world, "robot: ../robot.yaml", "robot: " + sim + "robot.yaml");
  replace(world, "patient:\n  present: true", "patient:\n  present: false");
  WorldFiles f{dir + "/board.yaml", dir + "/world.yaml"};
  std::ofstream(f.board) << board;
  std::ofstream(f.world) << world;
  return f;
}

TEST(PlantWorldSession, InAWorldTheSessionReferencesAndRecordsTheWorldsTruth) {
  const std::string out = temp_dir("in_world");
  const WorldFiles f = robot_only_world(temp_dir("in_world_files"));
  if (::testing::Test::HasFatalFailure()) return;
  TruthProbe probe;
  SessionOptions o = session(out, &probe);
  o.board_path = f.board;
  o.world = f.world;
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
  const nlohmann::json j = summary(out);
  EXPECT_EQ(j["world"].get<std::string>(), f.world);
  EXPECT_EQ(j["referencing"]["method"].get<std::string>(), "joint-sensor");
  EXPECT_TRUE(j["referencing"]["ok"].get<bool>());
  // The encoders counted from 0 at the neutral pose, yet the exercise ran where it was meant
  // to: the knee went through its range and came back.
  const nlohmann::json& t = j["truth"];
  EXPECT_GT(t["max_q_deg"][1].get<double>() - t["min_q_deg"][1].get<double>(), 20.0);
  // The world's thermal model ran: every winding warmed above the 25 degC it started at.
  ASSERT_TRUE(t["peak_winding_temp_C"].is_array());
  for (std::size_t k = 0; k < 3; ++k) EXPECT_GT(t["peak_winding_temp_C"][k].get<double>(), 25.0) << k;
  // Robot-only world, robot-only model: tracking as in the kind world (README: 0.018 deg rms).
  EXPECT_LT(r.rms_error_deg[1], 0.05);
}

TEST(PlantWorldSession, TheBoardNamesItsWorldRelativeToItself) {
  const std::string dir = temp_dir("board_world_files");
  const WorldFiles f = robot_only_world(dir);
  if (::testing::Test::HasFatalFailure()) return;
  const std::string out = temp_dir("board_world");
  SessionOptions o = session(out, nullptr);
  o.board_path = f.board;  // names "world.yaml", next to it
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
  EXPECT_EQ(summary(out)["world"].get<std::string>(), f.world);
}

TEST(PlantWorldSession, AWorldFileThatDoesNotLoadIsRefusedNamingIt) {
  expect_cli_refusal("--board " + kBoard + " --world /nonexistent/world.yaml",
                     "world file '/nonexistent/world.yaml' refused");
  expect_cli_refusal("--board " + kBenchBoard + " --world " + std::string(LLRR_SOURCE_DIR) +
                         "/boards/sim/worlds/nominal.yaml",
                     "needs the plant backend");
}

TEST(PlantWorldSession, JointSensorFaultsNeedAWorld) {
  // The shipped board without its world: the plant backend alone, absolute counts, no joint
  // sensors, no patient.
  const std::string dir = temp_dir("no_world");
  std::filesystem::create_directories(dir);
  std::ifstream in(kBoard);
  std::string board(std::istreambuf_iterator<char>(in), {});
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"robot: robot.yaml", "robot: " + std::string(LLRR_SOURCE_DIR) + "/boards/sim/robot.yaml"},
           {"    world: worlds/nominal.yaml\n", ""},
           {"  absolute: false", "  absolute: true"},
           {"commissioning: false", "commissioning: true"}}) {
    const auto at = board.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    board.replace(at, from.size(), to);
  }
  const auto js = board.find("\njoint_sensors:\n");
  ASSERT_NE(js, std::string::npos);
  board.erase(js + 1, board.find("\n\n", js + 1) - js);  // the section, up to its blank line
  std::ofstream(dir + "/board.yaml") << board;
  expect_cli_refusal("--board " + dir + "/board.yaml --inject joint-sensor-jump:knee:5@1",
                     "--inject joint-sensor-jump:knee:5@1 needs a world with joint sensors");
}

}  // namespace
}  // namespace llrr::firmware
