// Bad arguments are refused: non-zero exit, stderr names the argument, nothing written.
#include <gtest/gtest.h>

#include <fstream>
#include <ostream>

#include "cli_support.h"
#include "tests/support/run_command.h"

namespace llrr::test {
namespace {

struct BadRun {
  const char* case_name;
  const char* args;  // appended after `run --out DIR`
  const char* names;  // must appear in stderr
};

// Shown by gtest instead of a byte dump of the struct.
void PrintTo(const BadRun& c, std::ostream* os) { *os << "run --out DIR " << c.args; }

class LlrrSimRejects : public ::testing::TestWithParam<BadRun> {};

TEST_P(LlrrSimRejects, WithAClearErrorAndNoOutput) {
  const BadRun& c = GetParam();
  const auto dir = fresh_dir(std::string("bad_") + c.case_name);
  const CliResult r = run_llrr_sim(cat({"run --out ", dir.string(), " ", c.args}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find(c.names), std::string::npos) << "stderr: " << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(std::filesystem::is_empty(dir)) << "something was written to " << dir;
}

const BadRun kBadRuns[] = {
    {"unknown_scenario", "--scenario paper-fig9", "--scenario"},
    {"missing_scenario", "", "--scenario"},
    {"negative_duration", "--scenario paper-fig4 --duration=-1", "--duration"},
    {"zero_duration", "--scenario paper-fig4 --duration 0", "--duration"},
    {"text_duration", "--scenario paper-fig4 --duration 2s", "--duration"},
    {"inf_duration", "--scenario paper-fig4 --duration inf", "--duration"},
    {"fractional_ms_duration", "--scenario paper-fig4 --duration 0.0105", "--duration"},
    {"dt_not_dividing_1ms", "--scenario paper-fig4 --dt 3e-4", "--dt"},
    {"dt_above_1ms", "--scenario paper-fig4 --dt 2e-3", "--dt"},
    {"zero_dt", "--scenario paper-fig4 --dt 0", "--dt"},
    {"q0_two_values", "--scenario passive --q0 1,2", "--q0"},
    {"q0_four_values", "--scenario passive --q0 1,2,3,4", "--q0"},
    {"q0_empty_element", "--scenario passive --q0 1,,3", "--q0"},
    {"q0_not_a_number", "--scenario passive --q0 1,x,3", "--q0"},
    {"q0_nan", "--scenario passive --q0 1,nan,3", "--q0"},
    {"q0_inf", "--scenario passive --q0 1,2,-inf", "--q0"},
    {"voltages_two_values", "--scenario paper-fig4 --voltages 10,5", "--voltages"},
    {"voltages_trailing_junk", "--scenario paper-fig4 --voltages 10,5,3V", "--voltages"},
    {"voltages_without_motors", "--scenario passive --voltages 1,2,3", "--voltages"},
    {"missing_params_file", "--scenario paper-fig4 --params /nonexistent/robot.yaml", "--params"},
};

INSTANTIATE_TEST_SUITE_P(BadArguments, LlrrSimRejects, ::testing::ValuesIn(kBadRuns),
                         [](const auto& param_info) { return std::string(param_info.param.case_name); });

TEST(LlrrSimRejectsOut, AnOutDirThatCannotBeCreated) {
  const auto dir = fresh_dir("bad_out");
  const auto blocker = dir / "a_file";
  std::ofstream(blocker) << "not a directory\n";
  const CliResult r = run_llrr_sim(cat({"run --scenario paper-fig4 --out ", (blocker / "sub").string()}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--out"), std::string::npos) << r.err;
  const CliResult r2 = run_llrr_sim(cat({"run --scenario paper-fig4 --out ", blocker.string()}));
  EXPECT_NE(r2.exit_code, 0);
  EXPECT_NE(r2.err.find("--out"), std::string::npos) << r2.err;
  EXPECT_EQ(read_file(blocker), "not a directory\n");
}

TEST(LlrrSimRejectsParams, AMalformedParamsFile) {
  const auto dir = fresh_dir("bad_params");
  const auto yaml = dir / "robot.yaml";
  std::ofstream(yaml) << "links: [this is: not {valid\n";
  const auto out = dir / "out";
  const CliResult r = run_llrr_sim(cat({"run --scenario paper-fig4 --out ", out.string(), " --params ", yaml.string()}));
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.err.find("--params"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find(yaml.string()), std::string::npos) << "should name the file: " << r.err;
  EXPECT_FALSE(std::filesystem::exists(out / "paper-fig4.csv"));
}

TEST(LlrrSimRejectsDynamics, MalformedStateLists) {
  const struct {
    const char* args;
    const char* names;
  } cases[] = {
      {"dynamics --q 1,2 --qd 0,0,0", "--q"},
      {"dynamics --q 0,0,0 --qd a,0,0", "--qd"},
      {"dynamics --q 0,0,nan --qd 0,0,0", "--q"},
      {"dynamics --q 0,0,0", "--qd"},
      {"dynamics --q 0,0,0 --qd 0,0,0 --params /nonexistent/robot.yaml", "--params"},
  };
  for (const auto& c : cases) {
    const CliResult r = run_llrr_sim(c.args);
    EXPECT_NE(r.exit_code, 0) << c.args;
    EXPECT_NE(r.err.find(c.names), std::string::npos) << c.args << " -> " << r.err;
    EXPECT_TRUE(r.out.empty()) << c.args << " -> " << r.out;
  }
}

TEST(LlrrSimHelp, ListsEveryScenario) {
  const CliResult r = run_llrr_sim("--help");
  EXPECT_EQ(r.exit_code, 0);
  for (const char* name : {"paper-fig4", "paper-fig5-horizontal", "paper-fig5-hanging", "passive"}) {
    EXPECT_NE(r.out.find(name), std::string::npos) << name;
  }
}

// Exact exit codes (2: bad arguments) and the number messages of the shared parser.
TEST(LlrrSimRejectsNumbers, MalformedAndNonFiniteAreTold) {
  const struct {
    const char* args;
    const char* message;
  } cases[] = {
      {"run --scenario paper-fig4 --out /tmp/llrr_unused --duration abc", "--duration: 'abc' is not a number"},
      {"run --scenario paper-fig4 --out /tmp/llrr_unused --duration nan", "--duration: 'nan' is not a finite number"},
      {"run --scenario paper-fig4 --out /tmp/llrr_unused --dt 1e999", "--dt: '1e999' is not a finite number"},
      {"run --scenario paper-fig4 --out /tmp/llrr_unused --dt 0x1p-14", "--dt: '0x1p-14' is not a number"},
      {"dynamics --q 0,nan,0 --qd 0,0,0", "--q: element 2 (knee) of '0,nan,0': 'nan' is not a finite number"},
      {"run --scenario paper-fig4 --out ''", "--out: empty directory name"},
      {"run --scenario paper-fig4 --out /tmp/llrr_unused --frobnicate", "--frobnicate"},
      {"", "subcommand"},
  };
  for (const auto& c : cases) {
    const CliResult r = run_llrr_sim(c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << " -> " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << " -> " << r.err;
  }
  EXPECT_FALSE(std::filesystem::exists("/tmp/llrr_unused"));
  const CliResult help = run_llrr_sim("--help");
  EXPECT_NE(help.out.find("Exit codes: 0 done; 1 run-time error"), std::string::npos) << help.out;
  EXPECT_NE(help.out.find("2 bad arguments"), std::string::npos) << help.out;
}

// llrr-drive-emu (built where SocketCAN is): bad arguments are exit 1 and name the option;
// a well-formed command line gets as far as the CAN interface (exit 2 on a missing one).
TEST(DriveEmuRejects, BadNumbersWithTheOptionAndTheDocumentedCode) {
  const std::string bin = std::string(LLRR_BIN_DIR) + "/llrr-drive-emu";
  if (!std::filesystem::exists(bin)) GTEST_SKIP() << "llrr-drive-emu not built here";
  const std::string base = bin + " --board " + LLRR_SOURCE_DIR + "/boards/vcan-bench/board.yaml --iface llrr_none0 ";
  const struct {
    const char* args;
    int exit_code;
    const char* message;
  } cases[] = {
      {"--stop-answering nan", 1, "--stop-answering: 'nan' is not a finite number"},
      {"--exit-after-idle abc", 1, "--exit-after-idle: 'abc' is not a number"},
      {"--delay-feedback-ms inf", 1, "--delay-feedback-ms: 'inf' is not a finite number"},
      {"--drive-fault knee@abc", 1, "--drive-fault 'knee@abc': time 'abc' is not a number"},
      {"--drop-feedback nan", 1, "--drop-feedback 'nan': percentage 'nan' is not a finite number"},
      {"--drop-feedback ''", 1, "--drop-feedback: must not be empty"},
      {"--seed x", 1, "--seed"},
      {"--frobnicate", 1, "--frobnicate"},
      // A subnormal time is a number: parsed, then the interface is opened (and is missing).
      {"--drive-fault knee@1e-320", 2, "llrr_none0"},
      {"--seed 3", 2, "warning: --seed has no effect without --drop-feedback"},
      // The plant: --world and --start-q-deg as llrr-firmware's, refused before any socket.
      {"--world /nonexistent/world.yaml", 1, "--world: world file '/nonexistent/world.yaml' refused"},
      {"--world ''", 1, "--world: must not be empty"},
      {"--start-q-deg 1,2", 1, "--start-q-deg '1,2': not three comma-separated angles"},
      {"--start-q-deg -90,x,90", 1, "--start-q-deg '-90,x,90': knee angle 'x' is not a number"},
      {"--start-q-deg -90,0,400", 1, "--start-q-deg '-90,0,400': ankle angle '400' is not within +-360 deg"},
      {"--start-q-deg -90,0,nan", 1, "--start-q-deg '-90,0,nan': ankle angle 'nan' is not a finite number"},
  };
  for (const auto& c : cases) {
    const CommandResult r = run_command(base + c.args);
    EXPECT_EQ(r.exit_code, c.exit_code) << c.args << " -> " << r.err;
    EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << " -> " << r.err;
    // Bad arguments: refused before the interface is even opened (nothing sent).
    if (c.exit_code == 1) {
      EXPECT_EQ(r.err.find("llrr_none0"), std::string::npos) << c.args << " -> " << r.err;
    }
  }
  // Well-formed: the start line names the world and the pose before the interface is opened.
  const std::string world = std::string(LLRR_SOURCE_DIR) + "/boards/sim/worlds/heavy-leg.yaml";
  const CommandResult ok = run_command(base + "--world " + world + " --start-q-deg -83,-35,97");
  EXPECT_EQ(ok.exit_code, 2) << ok.err;
  EXPECT_NE(ok.err.find("world " + world + " ("), std::string::npos) << ok.err;
  EXPECT_NE(ok.err.find("start q -83.00, -35.00, 97.00 deg"), std::string::npos) << ok.err;
  EXPECT_EQ(ok.err.find("warning"), std::string::npos) << "the bench board matches a world: " << ok.err;
  const CommandResult board_world = run_command(base);
  EXPECT_NE(board_world.err.find("/boards/sim/worlds/nominal.yaml ("), std::string::npos) << board_world.err;
  EXPECT_NE(board_world.err.find("start q -90.00, 0.00, 90.00 deg"), std::string::npos) << board_world.err;
  const CommandResult help = run_command(bin + " --help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.out.find("2  the CAN interface failed"), std::string::npos) << help.out;
}

}  // namespace
}  // namespace llrr::test
