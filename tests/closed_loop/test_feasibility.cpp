// llrr-firmware refuses an exercise the drives cannot perform (firmware/exercise/feasibility.h)
// end to end: gait on the supine board needs more than the 24 V supply at the hip, so it is
// refused before any drive is enabled, through the same path as a kinematic refusal.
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
                             "supine posture", " V (limit 95 % of the 24 V supply = 22.8 V)"}) {
    EXPECT_NE(r.stderr_text.find(needle), std::string::npos) << needle << "\n" << r.stderr_text;
  }
  EXPECT_FALSE(std::filesystem::exists(out + "/telemetry.csv"));
  const nlohmann::json j = summary(out);
  EXPECT_EQ(j["end"], "refused");
  EXPECT_EQ(j["cycles"], 0);
  EXPECT_EQ(j["final_state"], "disabled");
}

// Lying, the hip holds the robot's straight leg at ~19 A: its winding estimate would pass the
// trip within the whole cpm-knee, so that is refused before anything moves, naming the heat.
TEST(FeasibilityRefusal, CpmKneeOnTheSupineBoardWouldOverheatTheHip) {
  const std::string out = temp_dir("cpm_knee_supine_heat");
  const CliRun r = run_cli("--board " + kSupine + " --exercise cpm-knee --out " + out + " --no-plots");
  EXPECT_EQ(r.exit_code, 1) << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("exercise 'cpm-knee' would overheat the hip motor in the supine posture: "),
            std::string::npos)
      << r.stderr_text;
  EXPECT_NE(r.stderr_text.find("reaches the 145 C trip"), std::string::npos) << r.stderr_text;
  const nlohmann::json j = summary(out);
  EXPECT_EQ(j["end"], "refused");
  EXPECT_EQ(j["cycles"].get<long>(), 0);
}

// The check does not refuse what the drives can do: cut to the 3 s that fit, it runs.
TEST(FeasibilityRefusal, CpmKneeOnTheSupineBoardStillRuns) {
  const std::string out = temp_dir("cpm_knee_supine");
  const CliRun r = run_cli("--board " + kSupine + " --exercise cpm-knee --duration 3 --out " + out + " --no-plots");
  EXPECT_EQ(r.exit_code, 0) << r.stderr_text;
  EXPECT_TRUE(std::filesystem::exists(out + "/telemetry.csv"));
  const nlohmann::json j = summary(out);
  EXPECT_EQ(j["end"], "completed");
  EXPECT_GT(j["cycles"].get<long>(), 0);
}

}  // namespace
