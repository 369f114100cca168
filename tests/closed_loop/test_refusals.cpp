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

#include "tests/support/sim_board_files.h"
#include "firmware/app/session.h"
#include "firmware/config/session_bounds.h"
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

// CLI11's own exit codes (105 validation, 106 required, 109 extras) never reach the shell:
// every bad argument is exit 1, the documented "refused" code.
TEST(CliRefusals, EveryBadArgumentIsExitOneWithItsMessage) {
  const std::string ok = "--board " + kBoard + " --exercise cpm-knee --out " + temp_dir("exact") + " --no-plots";
  const std::pair<std::string, std::string> cases[] = {
      {"--exercise cpm-knee --out " + temp_dir("exact"), "--board is required"},
      {ok + " --frobnicate", "--frobnicate"},
      {ok + " --duration abc", "--duration: 'abc' is not a number"},
      {ok + " --duration nan", "--duration: 'nan' is not a finite number"},
      {ok + " --duration inf", "--duration: 'inf' is not a finite number"},
      {ok + " --duration 0", "--duration: '0' is not in [0.001, 86400]"},
      {ok + " --observe-after-fault 0", "--observe-after-fault: '0' is not in (0, 30]"},
      {ok + " --observe-after-fault 45", "--observe-after-fault: '45' is not in (0, 30]"},
      {ok + " --observe-after-fault nan", "--observe-after-fault: 'nan' is not a finite number"},
      {ok + " --controller impedance --guidance nan", "--guidance: 'nan' is not a finite number"},
      {ok + " --controller impedance --guidance 30%", "--guidance: '30%' is not a number"},
      {ok + " --controller impedance --guidance 101", "--guidance: '101' is not in [0, 100]"},
      {ok + " --inject estop@abc", "--inject 'estop@abc': time 'abc' is not a number"},
      {ok + " --inject estop@nan", "--inject 'estop@nan': time 'nan' is not a finite number"},
      {ok + " --inject overruns:inf@1", "count 'inf' is not a finite number"},
      {ok + " --patient-torque knee:abc@1", "torque 'abc' is not a number"},
      {ok + " --patient-torque knee:nan@1", "torque 'nan' is not a finite number"},
      {ok + " --patient-torque knee:1e400@1", "torque '1e400' is not a finite number"},
      {ok + " --patient-torque knee:5@-inf", "time '-inf' is not a finite number"},
      {"--board " + kBoard + " --exercise '' --out " + temp_dir("exact"), "--exercise: must not be empty"},
      {"--board " + kBoard + " --exercise cpm-knee --out ''", "--out: must not be empty"},
  };
  for (const auto& [args, needle] : cases) {
    const llrr::test::CommandResult r = llrr::test::run_command(kBin + " " + args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(needle), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(r.err.find("range"), std::string::npos) << "CLI11's range wording: " << r.err;
    EXPECT_TRUE(r.out.empty()) << args << "\n" << r.out;
  }
  EXPECT_FALSE(std::filesystem::exists(temp_dir("exact"))) << "a bad argument creates nothing";
}

TEST(CliRefusals, HelpListsTheExitCodes) {
  const llrr::test::CommandResult r = llrr::test::run_command(kBin + " --help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* line : {"Exit codes:", "0  completed as planned", "1  refused", "2  ended by a latched fault",
                           "3  other error", "5  completed, but telemetry records were lost"}) {
    EXPECT_NE(r.out.find(line), std::string::npos) << line << "\n" << r.out;
  }
}

// 1e-320 is a subnormal double, a number like any other (std::stod threw out_of_range on it).
TEST(CliRefusals, ASubnormalTorqueIsANumber) {
  const std::string out = temp_dir("subnormal");
  const CliRun r = run_cli("--board " + kBoard + " --exercise cpm-knee --out " + out +
                           " --duration 1 --no-plots --patient-torque knee:1e-320@0.5");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out + "/summary.json");
  ASSERT_TRUE(in.good()) << r.output;
  EXPECT_EQ(nlohmann::json::parse(in)["end"], "completed");
}

// --patient: a commissioning board (no patient attached) refuses a profile, naming why; a
// board with a patient loads it (and refuses one outside its hard limits, before anything starts).
TEST(CliRefusals, PatientProfileOnTheCommandLine) {
  const std::string patients = std::string(LLRR_SOURCE_DIR) + "/boards/patients/";
  const std::string supine = std::string(LLRR_SOURCE_DIR) + "/boards/sim/supine.yaml";
  const CliRun on_sim = run_cli("--board " + supine + " --exercise cpm-knee --no-plots --patient " + patients +
                                "reference.yaml --out " + temp_dir("patient_sim"));
  EXPECT_EQ(on_sim.exit_code, 1) << on_sim.output;
  EXPECT_NE(on_sim.output.find("is commissioning (no patient attached)"), std::string::npos) << on_sim.output;
  const CliRun empty = run_cli("--board " + kBoard + " --exercise cpm-knee --patient '' --out " + temp_dir("patient_empty"));
  EXPECT_EQ(empty.exit_code, 1);
  EXPECT_NE(empty.output.find("--patient: must not be empty"), std::string::npos) << empty.output;
  // The standing sim board has a patient attached.
  const std::string board = kBoard;
  const CliRun missing = run_cli("--board " + board + " --exercise cpm-knee --no-plots --patient /no/such.yaml --out " +
                                 temp_dir("patient_missing"));
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_NE(missing.output.find("patient profile refused: /no/such.yaml"), std::string::npos) << missing.output;
  const CliRun narrow = run_cli("--board " + board + " --exercise cpm-knee --no-plots --patient " + patients +
                                "narrow-knee.yaml --out " + temp_dir("patient_narrow"));
  EXPECT_EQ(narrow.exit_code, 1);
  EXPECT_NE(narrow.output.find("exercise refused"), std::string::npos) << narrow.output;
  const CliRun fits = run_cli("--board " + board + " --exercise cpm-knee --no-plots --patient " + patients +
                              "small-female.yaml --out " + temp_dir("patient_fits"));
  EXPECT_EQ(fits.exit_code, 0) << fits.output;
}

TEST(CliRefusals, GuidanceNeedsTheImpedanceController) {
  const std::string base = "--board " + kBoard + " --exercise cpm-knee --no-plots --duration 1 --guidance 30";
  // boards/sim/board.yaml: controller.type computed-torque.
  const CliRun board_ct = run_cli(base + " --out " + temp_dir("guid_board"));
  EXPECT_EQ(board_ct.exit_code, 1) << board_ct.output;
  EXPECT_NE(board_ct.output.find("--guidance applies to the impedance controller only; this session's controller is "
                                 "computed-torque (the board's controller.type)"),
            std::string::npos)
      << board_ct.output;
  const CliRun pid = run_cli(base + " --controller pid --out " + temp_dir("guid_pid"));
  EXPECT_EQ(pid.exit_code, 1) << pid.output;
  EXPECT_NE(pid.output.find("this session's controller is pid (--controller)"), std::string::npos) << pid.output;
  EXPECT_FALSE(std::filesystem::exists(temp_dir("guid_pid") + "/telemetry.csv"));

  const std::string out = temp_dir("guid_imp");
  const CliRun imp = run_cli(base + " --controller impedance --out " + out);
  EXPECT_EQ(imp.exit_code, 0) << imp.output;
  std::ifstream in(out + "/summary.json");
  ASSERT_TRUE(in.good());
  EXPECT_EQ(nlohmann::json::parse(in)["controller"], "impedance");
}

// The vcan bench board (backend.type: socketcan): refused while loading the board, before
// any CAN socket is opened, so no CAN interface is needed to see it.
TEST(CliRefusals, PlantOnlyOptionsOnASocketcanBoard) {
  const std::string bench = std::string(LLRR_SOURCE_DIR) + "/boards/vcan-bench/board.yaml";
  const std::string base = "--board " + bench + " --exercise cpm-knee --no-plots --out " + temp_dir("bench");
  const std::pair<std::string, std::string> cases[] = {
      {" --patient-torque knee:5@1", "--patient-torque knee:5@1 needs the plant backend"},
      {" --inject encoder-jump:knee@1", "--inject encoder-jump:knee@1 needs the plant backend"},
      {" --inject overruns:3@1 --inject estop@1", "--inject estop@1 needs the plant backend"},
  };
  for (const auto& [args, needle] : cases) {
    const CliRun r = run_cli(base + args);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << args << "\n" << r.output;
    EXPECT_NE(r.output.find("backend.type: socketcan"), std::string::npos) << r.output;
  }
  EXPECT_FALSE(std::filesystem::exists(temp_dir("bench")));
}

// An event after the planned end was silently never applied; now it is refused before any
// drive is enabled, naming the option and both times.
TEST(CliRefusals, EventsAfterThePlannedEnd) {
  const std::string base = "--board " + kBoard + " --exercise cpm-knee --no-plots --duration 2";
  const std::pair<std::string, std::string> cases[] = {
      {" --inject estop@3", "--inject estop@3: time 3 s is after the session's planned end at 2 s (--duration)"},
      {" --patient-torque knee:5@2.5",
       "--patient-torque knee:5@2.5: time 2.5 s is after the session's planned end at 2 s (--duration)"},
  };
  for (const auto& [args, needle] : cases) {
    const std::string out = temp_dir("late");
    const CliRun r = run_cli(base + args + " --out " + out);
    EXPECT_EQ(r.exit_code, 1) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(needle), std::string::npos) << args << "\n" << r.output;
    std::ifstream in(out + "/summary.json");
    ASSERT_TRUE(in.good()) << r.output;
    const nlohmann::json j = nlohmann::json::parse(in);
    EXPECT_EQ(j["end"], "refused");
    EXPECT_EQ(j["cycles"], 0) << "nothing ran";
    EXPECT_FALSE(std::filesystem::exists(out + "/telemetry.csv"));
  }
  // Without --duration the end is the exercise's; one hour later is after it.
  const CliRun r = run_cli("--board " + kBoard + " --exercise cpm-knee --no-plots --inject estop@3600 --out " +
                           temp_dir("late_ex"));
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("--inject estop@3600: time 3600 s is after the session's planned end at "), std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("(settle and exercise)"), std::string::npos) << r.output;

  // Within the session the same injection is applied: the e-stop ends it in a fault.
  const CliRun in_time = run_cli(base + " --inject estop@1.5 --out " + temp_dir("in_time"));
  EXPECT_EQ(in_time.exit_code, 2) << in_time.output;
}

TEST(CliRefusals, ADurationBeyondTheExerciseIsWarnedAbout) {
  const llrr::test::CommandResult r = llrr::test::run_command(
      kBin + " --board " + kBoard + " --exercise cpm-knee --no-plots --duration 3600 --out " + temp_dir("long"));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: --duration 3600 s is after the exercise's planned end at "), std::string::npos)
      << r.err;
  EXPECT_NE(r.err.find("the session ends with the exercise"), std::string::npos) << r.err;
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

// --- bounded sessions: max_session_s and the telemetry's size, refused before anything moves ---

// boards/sim/board.yaml (and its robot) copied into its own directory, with `extra` appended.
std::string board_with(const std::string& name, const std::string& extra) {
  const auto dir = std::filesystem::path(::testing::TempDir()) / ("llrr_board_" + name);
  llrr::test::copy_sim_board_files(dir);
  std::ifstream in(kBoard);
  std::ofstream out(dir / "board.yaml");
  out << in.rdbuf() << "\n" << extra;
  return (dir / "board.yaml").string();
}

nlohmann::json summary_of(const std::string& out_dir) {
  std::ifstream in(out_dir + "/summary.json");
  return in.good() ? nlohmann::json::parse(in) : nlohmann::json{};
}

// knee 0 -> 60 deg at 0.1 deg/s, 1000 times: 1.2 million seconds (two weeks).
const char* kSlowThousand = "name: slow\ntype: cpm\njoint: knee\nfrom_deg: 0\nto_deg: 60\nspeed_deg_s: 0.1\n"
                            "repetitions: 1000\n";

TEST(CliRefusals, ASessionLongerThanTheBoardsMaxSessionIsRefused) {
  const std::string board = board_with("short", "max_session_s: 3\n");
  const std::string out = temp_dir("max_session");
  // cpm-knee: 5 s of exercise after the 0.2 s settle.
  const CliRun r = run_cli("--board " + board + " --exercise cpm-knee --out " + out + " --no-plots");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("session of 5.2 s (exercise 'cpm-knee' with its soft start and settle) is longer than "
                          "max_session_s = 3 s in the board file " + board),
            std::string::npos)
      << r.output;
  EXPECT_EQ(summary_of(out)["end"], "refused");
  EXPECT_EQ(summary_of(out)["cycles"], 0);
  EXPECT_FALSE(std::filesystem::exists(out + "/telemetry.csv"));
  // A --duration beyond the cap names --duration; within it, the session runs.
  const CliRun hold = run_cli("--board " + board + " --exercise gait --duration 10 --out " +
                              temp_dir("max_session_hold") + " --no-plots");
  EXPECT_EQ(hold.exit_code, 1) << hold.output;
  EXPECT_NE(hold.output.find("session of 10.0 s (--duration) is longer than max_session_s = 3 s"), std::string::npos)
      << hold.output;
  const CliRun cut = run_cli("--board " + board + " --exercise cpm-knee --duration 2 --out " +
                             temp_dir("max_session_cut") + " --no-plots");
  EXPECT_EQ(cut.exit_code, 0) << cut.output;
}

TEST(CliRefusals, AThousandSlowRepetitionsAreRefusedByTheDefaultCapAndRunCutShort) {
  const std::string f = write_exercise("slow-thousand", kSlowThousand);
  const std::string out = temp_dir("slow");
  const CliRun r = run_cli("--board " + kBoard + " --exercise " + f + " --out " + out + " --no-plots");
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("session of 1200000.2 s (exercise 'slow' with its soft start and settle) is longer than "
                          "max_session_s = 14400 s in the board file " + kBoard),
            std::string::npos)
      << r.output;
  EXPECT_EQ(summary_of(out)["cycles"], 0);
  // --duration 2: only the first 2 s (and the stop from there) are validated, and it runs.
  const std::string cut = temp_dir("slow_cut");
  const CliRun c = run_cli("--board " + kBoard + " --exercise " + f + " --duration 2 --out " + cut + " --no-plots");
  EXPECT_EQ(c.exit_code, 0) << c.output;
  EXPECT_EQ(summary_of(cut)["end"], "completed");
}

TEST(BoardFile, MaxSessionOutOfItsRangeIsRefusedWithTheKeyAndTheRange) {
  const std::string board = board_with("too_long", "max_session_s: 100000\n");
  try {
    (void)load_board_config(board);
    FAIL() << "accepted";
  } catch (const std::exception& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find(board), std::string::npos) << m;
    EXPECT_NE(m.find("max_session_s = 100000"), std::string::npos) << m;
    EXPECT_NE(m.find("[1, 86400] s"), std::string::npos) << m;
  }
  EXPECT_EQ(load_board_config(kBoard).max_session_s, 14400.0);
}

TEST(SessionRefusals, TelemetryLargerThanTheFreeDiskSpaceIsRefused) {
  SessionOptions o;
  o.board_path = kBoard;
  o.exercise = "cpm-knee";
  o.plots = false;
  o.out_dir = temp_dir("disk_full");
  o.free_disk_bytes = [](const std::string&) -> std::optional<std::uint64_t> { return 1000; };
  const SessionResult r = run_session(o);
  EXPECT_EQ(r.end, SessionEnd::kRefused);
  EXPECT_EQ(r.cycles, 0u);
  // 5.2 s planned + the 5 s time cap + the 0.2 s observation after a fault + the end
  // sequence's bound (a rest move across the knee's whole 122 deg soft range at 10 deg/s,
  // 12.2 s, + 0.3 s settle + 1 s ramp + 3 s standstill timeout + 0.3 s standstill: 16.8 s) at
  // 1 kHz: 27 200 rows at most.
  EXPECT_NE(r.reason.find("the session's records would need up to "), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("(27200 rows of telemetry.csv x at most " + std::to_string(telemetry_row_bytes_bound()) +
                          " bytes"),
            std::string::npos)
      << r.reason;
  EXPECT_NE(r.reason.find("but only 1.0 kB is free in " + o.out_dir), std::string::npos) << r.reason;
  EXPECT_FALSE(std::filesystem::exists(o.out_dir + "/telemetry.csv"));
  EXPECT_EQ(summary_of(o.out_dir)["end"], "refused");
}

TEST(SessionRefusals, TheTelemetryEstimateBoundsWhatASessionWrites) {
  SessionOptions o;
  o.board_path = kBoard;
  o.exercise = std::string(LLRR_SOURCE_DIR) + "/boards/sim/exercises/gait-70.yaml";
  o.duration_s = 3.0;
  o.plots = false;
  o.keep_telemetry = false;
  o.out_dir = temp_dir("disk_estimate");
  std::uint64_t estimate = 0;
  // Exactly the estimate free: accepted (the estimate is all a session may need).
  o.free_disk_bytes = [&estimate](const std::string&) -> std::optional<std::uint64_t> {
    // (3 s + the 5 s cap + 0.2 s observation + the end sequence's 16.8 s bound) at 1 kHz
    estimate = telemetry_size_estimate_bytes(25000);
    return estimate;
  };
  const SessionResult r = run_session(o);
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << r.reason;
  std::ifstream csv(o.out_dir + "/telemetry.csv");
  std::string line;
  std::size_t longest = 0, rows = 0;
  std::getline(csv, line);  // header
  while (std::getline(csv, line)) {
    longest = std::max(longest, line.size() + 1);
    ++rows;
  }
  EXPECT_GT(rows, 2000u);
  EXPECT_LE(longest, telemetry_row_bytes_bound());
  // The bound by hand: 17 (t_s, %.6f below 1e9 s) + 3 + 1 + 10 + 15 x 14 (%.7g) + 9 x 12 (%.5g)
  // + 6 x 5 + 10, 34 commas and the newline.
  EXPECT_LE(telemetry_row_bytes_bound(), 424u);
  EXPECT_LE(std::filesystem::file_size(o.out_dir + "/telemetry.csv"), estimate);
  EXPECT_TRUE(free_disk_bytes(o.out_dir).has_value());
  EXPECT_FALSE(free_disk_bytes(o.out_dir + "/no/such/dir").has_value());
}

}  // namespace
}  // namespace llrr::firmware
