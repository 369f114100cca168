// The scenario library on its own: definitions, step/duration rules, the recorded rows.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "independent_model.h"
#include "sim/scenarios/run.h"
#include "sim/scenarios/scenario.h"

namespace llrr::sim {
namespace {

TEST(Scenarios, AreThePapersFourWithTheirDefinitions) {
  ASSERT_EQ(scenarios().size(), 4u);
  const ScenarioDefinition* fig4 = find_scenario("paper-fig4");
  ASSERT_NE(fig4, nullptr);
  EXPECT_FALSE(fig4->options.links);
  EXPECT_FALSE(fig4->options.gravity);
  EXPECT_TRUE(fig4->options.rotor_inertia && fig4->options.friction && fig4->options.motors);
  EXPECT_EQ(fig4->voltages_V, (std::array<double, 3>{10.0, 5.0, 3.0}));
  EXPECT_EQ(fig4->duration_s, 2.0);

  const ScenarioDefinition* horiz = find_scenario("paper-fig5-horizontal");
  ASSERT_NE(horiz, nullptr);
  EXPECT_TRUE(horiz->options.links);
  EXPECT_FALSE(horiz->options.gravity);
  EXPECT_EQ(horiz->q0_rad, (std::array<double, 3>{0.0, 0.0, 0.0}));
  EXPECT_EQ(horiz->voltages_V, (std::array<double, 3>{10.0, 0.0, 0.0}));

  const ScenarioDefinition* hang = find_scenario("paper-fig5-hanging");
  ASSERT_NE(hang, nullptr);
  EXPECT_TRUE(hang->options.links && hang->options.gravity);
  EXPECT_EQ(hang->q0_rad[0], -std::numbers::pi / 2.0);
  EXPECT_EQ(hang->voltages_V, (std::array<double, 3>{10.0, 0.0, 0.0}));

  const ScenarioDefinition* passive = find_scenario("passive");
  ASSERT_NE(passive, nullptr);
  EXPECT_TRUE(passive->options.links && passive->options.gravity);
  EXPECT_FALSE(passive->options.friction || passive->options.motors || passive->options.rotor_inertia);
  EXPECT_TRUE(passive->conserves_energy);
  EXPECT_EQ(passive->q0_rad, (std::array<double, 3>{0.3, -0.2, 0.1}));

  EXPECT_EQ(find_scenario("paper-fig6"), nullptr);
}

TEST(StepsPerSample, AcceptsStepsThatDivideOneMillisecond) {
  EXPECT_EQ(steps_per_sample(1e-4), 10u);
  EXPECT_EQ(steps_per_sample(2.5e-4), 4u);
  EXPECT_EQ(steps_per_sample(5e-4), 2u);
  EXPECT_EQ(steps_per_sample(1e-3), 1u);
  EXPECT_EQ(steps_per_sample(1e-5), 100u);
  EXPECT_EQ(steps_per_sample(1e-3 / 3.0), 3u);  // a rounding away from exact is fine
}

TEST(StepsPerSample, RefusesOthers) {
  for (double dt : {3e-4, 1.5e-3, 2e-3, 0.0, -1e-4, std::nan(""), 0.00011}) {
    EXPECT_THROW((void)steps_per_sample(dt), ScenarioError) << dt;
  }
}

TEST(SampleCount, IsWholeMillisecondsWithinLimits) {
  EXPECT_EQ(sample_count(2.0), 2000u);
  EXPECT_EQ(sample_count(0.001), 1u);
  EXPECT_EQ(sample_count(0.3), 300u);  // 0.3 / 0.001 is 299.99999999999994 in binary
  for (double d : {0.0, -1.0, 0.0005, 2.0004, kMaxDuration_s + 1.0, std::numeric_limits<double>::infinity()}) {
    EXPECT_THROW((void)sample_count(d), ScenarioError) << d;
  }
}

TEST(RunScenario, RecordsEveryMillisecondWithTheAppliedVoltages) {
  ScenarioRequest req = default_request(*find_scenario("paper-fig4"));
  req.duration_s = 0.02;
  req.dt_s = 5e-4;
  const ScenarioResult r = run_scenario(req);
  ASSERT_EQ(r.rows.size(), 21u);
  EXPECT_EQ(r.steps, 40u);
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    EXPECT_DOUBLE_EQ(r.rows[k][0], 1e-3 * double(k));
    EXPECT_EQ(r.rows[k][10], 10.0);
    EXPECT_EQ(r.rows[k][11], 5.0);
    EXPECT_EQ(r.rows[k][12], 3.0);
  }
  // From rest: the first row is the initial state.
  for (std::size_t c = 1; c <= 9; ++c) EXPECT_EQ(r.rows[0][c], 0.0) << c;
  // The current has risen towards U/R within the first milliseconds.
  EXPECT_GT(r.peak_abs_current_A[0], 0.0);
  EXPECT_LT(r.peak_abs_current_A[0], 10.0 / 1.2);
  EXPECT_FALSE(r.energy.has_value());
}

TEST(RunScenario, RefusesNonFiniteInitialStateOrVoltage) {
  ScenarioRequest req = default_request(*find_scenario("paper-fig5-horizontal"));
  req.q0_rad[1] = std::nan("");
  EXPECT_THROW((void)run_scenario(req), ScenarioError);
  req = default_request(*find_scenario("paper-fig5-horizontal"));
  req.voltages_V[2] = std::numeric_limits<double>::infinity();
  EXPECT_THROW((void)run_scenario(req), ScenarioError);
}

TEST(RunScenario, PassiveReportsASmallEnergyDrift) {
  const ScenarioResult r = run_scenario(default_request(*find_scenario("passive")));
  ASSERT_TRUE(r.energy.has_value());
  // The initial energy is the potential energy at q0 from rest; check it independently.
  const test::Table2 p;
  EXPECT_NEAR(r.energy->initial_J, test::potential_energy_J(p, {0.3, -0.2, 0.1}), 1e-9);
  EXPECT_GT(r.energy->peak_kinetic_J, 10.0);
  EXPECT_LT(r.energy->relative, 1e-6);
  for (const CsvRow& row : r.rows) ASSERT_EQ(row[10], 0.0);
}

}  // namespace
}  // namespace llrr::sim
