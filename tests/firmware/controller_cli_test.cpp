// llrr-controller on the host: it refuses what it is not (a board whose backend is not the
// robot's SocketCAN, llrr-firmware's simulation options), and its command line is the one it
// shares with llrr-firmware (same shared options, same fault table).
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "tests/support/run_command.h"

namespace llrr {
namespace {

const std::string kBin = LLRR_BIN_DIR;
const std::string kSimBoard = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";
const std::string kBenchBoard = std::string(LLRR_SOURCE_DIR) + "/boards/vcan-bench/board.yaml";

std::string out_dir(const std::string& name) {
  const std::string d = kBin + "/../tests/firmware/controller-cli/" + name;
  std::filesystem::remove_all(d);
  return d;
}

TEST(ControllerCli, RefusesTheSimulatedPlantBoardNamingTheFileAndTheKey) {
  const std::string dir = out_dir("sim-board");
  const auto r = test::run_command(kBin + "/llrr-controller --board " + kSimBoard + " --exercise cpm-knee --out " + dir);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find(kSimBoard + ": backend.type: plant"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("backend.type: socketcan"), std::string::npos) << r.err;
  // Refused before anything: no session record, no telemetry.
  EXPECT_FALSE(std::filesystem::exists(dir + "/telemetry.csv"));
  EXPECT_EQ(r.out, "");
}

TEST(ControllerCli, LlrrFirmwareRunsTheSameBoard) {
  // The refusal above is llrr-controller's, not the board's.
  const auto r = test::run_command(kBin + "/llrr-firmware --board " + kSimBoard +
                                   " --exercise cpm-knee --duration 0.3 --no-plots --out " + out_dir("firmware-sim"));
  EXPECT_EQ(r.exit_code, 0) << r.out << r.err;
}

TEST(ControllerCli, RefusesTheSimulationOptions) {
  for (const std::string option : {"--inject estop@1", "--patient-torque knee:2@1", "--world x.yaml",
                                   "--start-q-deg 0,10,0", "--no-plots"}) {
    const auto r = test::run_command(kBin + "/llrr-controller --board " + kBenchBoard +
                                     " --exercise cpm-knee --out " + out_dir("options") + " " + option);
    EXPECT_EQ(r.exit_code, 1) << option << ": " << r.out << r.err;
    const std::string name = option.substr(0, option.find(' '));
    EXPECT_NE(r.err.find(name), std::string::npos) << option << ": " << r.err;
    EXPECT_NE(r.err.find("not expected"), std::string::npos) << option << ": " << r.err;
  }
}

TEST(ControllerCli, RequiresAnExercise) {
  const auto r = test::run_command(kBin + "/llrr-controller --board " + kBenchBoard + " --out " + out_dir("no-exercise"));
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("--exercise"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--home"), std::string::npos) << r.err;  // the other way to start a session
}

// The robot's board references its joints with its joint sensors at every start: homing into
// the end stops is refused there, by the shared referencing rules, before the bus (can0, not
// on this machine) is opened.
TEST(ControllerCli, HomeOnTheRobotsBoardIsRefusedAsNotApplicable) {
  const std::string robot_board = std::string(LLRR_SOURCE_DIR) + "/boards/llrr-controller/board.yaml";
  for (const std::string exercise : {"", " --exercise cpm-knee"}) {
    const std::string dir = out_dir("home-robot");
    const auto r = test::run_command(kBin + "/llrr-controller --board " + robot_board + " --home --no-realtime --out " +
                                     dir + exercise);
    EXPECT_EQ(r.exit_code, 1) << exercise << ": " << r.out << r.err;
    EXPECT_NE(r.err.find("--home is not applicable"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("has joint_sensors"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("can0"), std::string::npos) << "the bus was not to be opened: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir + "/telemetry.csv"));
  }
}

TEST(ControllerCli, SharesItsOptionsWithLlrrFirmware) {
  const auto robot = test::run_command(kBin + "/llrr-controller --help");
  const auto host = test::run_command(kBin + "/llrr-firmware --help");
  ASSERT_EQ(robot.exit_code, 0) << robot.err;
  ASSERT_EQ(host.exit_code, 0) << host.err;
  for (const char* option : {"--board", "--exercise", "--patient", "--controller", "--guidance", "--duration", "--out",
                             "--realtime", "--observe-after-fault", "--list-faults"}) {
    EXPECT_NE(robot.out.find(option), std::string::npos) << option;
    EXPECT_NE(host.out.find(option), std::string::npos) << option;
  }
  for (const char* option : {"--inject", "--patient-torque", "--world", "--start-q-deg", "--no-plots"}) {
    EXPECT_EQ(robot.out.find(option), std::string::npos) << option;
    EXPECT_NE(host.out.find(option), std::string::npos) << option;
  }
  EXPECT_NE(robot.out.find("--no-realtime"), std::string::npos) << "the robot paces in real time unless told not to";
  const std::string codes = host.out.substr(host.out.find("Exit codes:"));
  EXPECT_NE(robot.out.find(codes), std::string::npos) << robot.out;
}

TEST(ControllerCli, ListsTheSameFaultTable) {
  for (const std::string json : {"", " --json"}) {
    const auto robot = test::run_command(kBin + "/llrr-controller --list-faults" + json);
    const auto host = test::run_command(kBin + "/llrr-firmware --list-faults" + json);
    EXPECT_EQ(robot.exit_code, 0) << robot.err;
    EXPECT_FALSE(robot.out.empty());
    EXPECT_EQ(robot.out, host.out);
  }
  const auto r = test::run_command(kBin + "/llrr-controller --list-faults --board " + kBenchBoard);
  EXPECT_EQ(r.exit_code, 1) << r.out;
}

TEST(ControllerCli, BadValuesAreRefusedAsByLlrrFirmware) {
  for (const std::string option : {"--observe-after-fault 0", "--duration -1", "--controller lqr", "--guidance 101"}) {
    const std::string args = " --board " + kBenchBoard + " --exercise cpm-knee --out " + out_dir("values") + " " + option;
    const auto robot = test::run_command(kBin + "/llrr-controller" + args);
    const auto host = test::run_command(kBin + "/llrr-firmware" + args);
    EXPECT_EQ(robot.exit_code, 1) << option << ": " << robot.err;
    EXPECT_EQ(host.exit_code, 1) << option << ": " << host.err;
    EXPECT_EQ(robot.err, host.err) << option;
  }
}

}  // namespace
}  // namespace llrr
