// llrr-sim caps a run's RK4 steps (sim::kMaxSteps): a step count beyond it is a bad argument,
// refused before anything is written, and the library refuses it too.
#include <gtest/gtest.h>

#include "cli_support.h"
#include "sim/scenarios/run.h"
#include "sim/scenarios/scenario.h"

namespace llrr::test {
namespace {

TEST(LlrrSimStepCap, SixHundredSecondsAtOneNanosecondIsRefusedAsABadArgument) {
  const auto dir = fresh_dir("step_cap");
  const CliResult r = run_llrr_sim(cat({"run --out ", dir.string(), " --scenario passive --dt 1e-9 --duration 600"}));
  EXPECT_EQ(r.exit_code, 2);  // llrr-sim's bad-arguments code
  EXPECT_NE(r.err.find("llrr-sim: error: --dt: 600 s at a 1e-09 s step is 6e+11 RK4 steps, more than the cap of "
                       "6e+07 (600 s at a 1e-05 s step); use a larger --dt or a shorter --duration"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_TRUE(std::filesystem::is_empty(dir));
  // A step the board files allow (1 us) is refused from just over a minute.
  const CliResult d = run_llrr_sim(cat({"run --out ", dir.string(), " --scenario passive --dt 1e-6 --duration 61"}));
  EXPECT_EQ(d.exit_code, 2);
  EXPECT_NE(d.err.find("--dt: 61 s at a 1e-06 s step is 6.1e+07 RK4 steps"), std::string::npos) << d.err;
}

TEST(StepCount, IsDurationOverStepUpToTheCap) {
  EXPECT_EQ(sim::step_count(2.0, 1e-4), 20'000u);
  EXPECT_EQ(sim::step_count(600.0, 1e-5), 60'000'000u);  // exactly the cap
  EXPECT_EQ(sim::step_count(60.0, 1e-6), 60'000'000u);
  EXPECT_THROW((void)sim::step_count(600.0, 5e-6), sim::ScenarioError);
  EXPECT_THROW((void)sim::step_count(60.001, 1e-6), sim::ScenarioError);
  // The library itself refuses, before integrating anything.
  sim::ScenarioRequest req = sim::default_request(*sim::find_scenario("passive"));
  req.dt_s = 1e-9;
  req.duration_s = 600.0;
  EXPECT_THROW((void)sim::run_scenario(req), sim::ScenarioError);
}

}  // namespace
}  // namespace llrr::test
