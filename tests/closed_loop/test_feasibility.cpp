// llrr-firmware refuses an exercise the drives cannot perform (firmware/exercise/feasibility.h)
// end to end: on the supine board holding the straight leg needs more than the hip's torque
// cap, so every exercise is refused before any drive is enabled, through the same path as a
// kinematic refusal.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "tests/support/run_command.h"

namespace {

const std::string kBin = std::string(LLRR_BIN_DIR) + "/llrr-firmware";
const std::string kSupine = std::string(LLRR_SOURCE_DIR) + "/boards/sim/supine.yaml";

struct CliRun {
  int exit_code = -1;
  std::string stderr_text;  // stdout is discarded
};

CliRun run_cli(const std::string& args) {
  const llrr::test::CommandResult r = llrr::test::run_command(kBin + " " + args);
  return {r.exit_code, r.err};
}

std::string temp_dir(const std::string& name) {
  const auto d = std::filesystem::path(::testing::TempDir()) / ("llrr_feasibility_" + name);
  std::filesystem::remove_all(d);
  return d.string();
}

nlohmann::json summary(const std::string& out) {
  std::ifstream in(out + "/summary.json");
  EXPECT_TRUE(in.good()) << out;
  return in.good() ? nlohmann::json::parse(in) : nlohmann::json{};
}

TEST(FeasibilityRefusal, GaitOnTheSupineBoardIsRefusedBeforeAnythingMoves) {
  const std::string out = temp_dir("gait_supine");
  const CliRun r = run_cli("--board " + kSupine + " --exercise gait --out " + out + " --no-plots");
  EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
  for (const char* needle : {"session refused", "exercise refused", "exercise 'gait' is beyond the hip drive",
                             "supine posture", "above its torque cap of 27.4 N m (limits.hip.torque_max_Nm"}) {
    EXPECT_NE(r.stderr_text.find(needle), std::string::npos) << needle << "\n" << r.stderr_text;
  }
  EXPECT_FALSE(std::filesystem::exists(out + "/telemetry.csv"));
  const nlohmann::json j = summary(out);
  EXPECT_EQ(j["end"], "refused");
  EXPECT_EQ(j["cycles"], 0);
  EXPECT_EQ(j["final_state"], "disabled");
}

// Lying, the hip holds the robot's straight leg with 28.7 N m (18.9 A): beyond its 27.4 N m cap,
// so even cpm-knee cut to 3 s is refused before anything moves, naming the torque. (With the
// former 22 A current limit, above the 20 A stall current, it ran 3 s.)
TEST(FeasibilityRefusal, CpmKneeOnTheSupineBoardIsBeyondTheHipsTorqueCap) {
  const std::string out = temp_dir("cpm_knee_supine");
  const CliRun r = run_cli("--board " + kSupine + " --exercise cpm-knee --duration 3 --out " + out + " --no-plots");
  EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("exercise 'cpm-knee' is beyond the hip drive in the supine posture: it needs "
                               "28.70 N m, above its torque cap"),
            std::string::npos)
      << r.stderr_text;
  EXPECT_FALSE(std::filesystem::exists(out + "/telemetry.csv"));
  const nlohmann::json j = summary(out);
  EXPECT_EQ(j["end"], "refused");
  EXPECT_EQ(j["cycles"].get<long>(), 0);
}

}  // namespace
