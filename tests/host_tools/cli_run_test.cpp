// `llrr-sim run`: the CSV interface, 1 ms sampling, the PNG, and the physics of the paper's
// scenarios checked against closed-form expectations.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "cli_support.h"
#include "independent_model.h"

namespace llrr::test {
namespace {

constexpr const char* kHeader =
    "t_s,q1_rad,q2_rad,q3_rad,qd1_rad_s,qd2_rad_s,qd3_rad_s,i1_A,i2_A,i3_A,u1_V,u2_V,u3_V";

bool starts_with_png_magic(const std::filesystem::path& png) {
  const std::string bytes = read_file(png);
  return bytes.size() > 8 && bytes.compare(0, 8, std::string("\x89PNG\r\n\x1a\n", 8)) == 0;
}

TEST(LlrrSimRun, WritesExactHeaderOneMsRowsAndAPng) {
  const auto dir = fresh_dir("header");
  const CliResult r = run_llrr_sim(cat({"run --scenario paper-fig4 --duration 0.05 --out ", dir.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv csv = read_csv(dir / "paper-fig4.csv");
  EXPECT_EQ(csv.header_line, kHeader);
  ASSERT_EQ(csv.rows.size(), 51u);  // 0.05 s / 1 ms + 1
  for (std::size_t k = 0; k < csv.rows.size(); ++k) EXPECT_NEAR(csv.rows[k][0], 1e-3 * double(k), 1e-12) << k;
  EXPECT_TRUE(starts_with_png_magic(dir / "paper-fig4.png"));
  EXPECT_TRUE(std::filesystem::exists(dir / "paper-fig4.gp"));
  // One summary line naming the outputs.
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << r.out;
  EXPECT_NE(r.out.find("paper-fig4: 0.050 s, 500 steps of 0.1 ms"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find((dir / "paper-fig4.csv").string()), std::string::npos) << r.out;
  EXPECT_NE(r.out.find((dir / "paper-fig4.png").string()), std::string::npos) << r.out;
}

TEST(LlrrSimRun, SamplingIsIndependentOfTheStep) {
  const auto dir = fresh_dir("dt");
  const CliResult r = run_llrr_sim(cat({"run --scenario paper-fig5-hanging --duration 0.2 --dt 2.5e-4 --out ", dir.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("800 steps of 0.25 ms"), std::string::npos) << r.out;
  const Csv csv = read_csv(dir / "paper-fig5-hanging.csv");
  ASSERT_EQ(csv.rows.size(), 201u);
  EXPECT_NEAR(csv.rows.back()[0], 0.2, 1e-12);
}

TEST(LlrrSimRun, PaperFig4ReachesTheAnalyticSteadySpeedOfEachDrive) {
  const auto dir = fresh_dir("fig4");
  const CliResult r = run_llrr_sim(cat({"run --scenario paper-fig4 --out ", dir.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv csv = read_csv(dir / "paper-fig4.csv");
  ASSERT_EQ(csv.rows.size(), 2001u);  // default 2 s
  const Table2 p;
  const double U[3] = {10.0, 5.0, 3.0};
  const auto& last = csv.rows.back();
  for (int j = 0; j < 3; ++j) {
    SCOPED_TRACE(j);
    const double w = bare_drive_steady_speed_rad_s(p, U[j]);
    EXPECT_NEAR(last[csv.col(joint_column("qd", j, "_rad_s"))], w, 0.005 * std::abs(w));
    const double i_ss = (U[j] - p.Ke_V_s * p.Kg * w) / p.R_Ohm;
    EXPECT_NEAR(last[csv.col(joint_column("i", j, "_A"))], i_ss, 0.005 * std::abs(i_ss));
    EXPECT_EQ(last[csv.col(joint_column("u", j, "_V"))], U[j]);
  }
}

TEST(LlrrSimRun, VoltagesOverrideTheScenarioIncludingReverse) {
  const auto dir = fresh_dir("fig4v");
  const CliResult r = run_llrr_sim(cat({"run --scenario paper-fig4 --duration 1 --voltages=6,-4,2 --out ", dir.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv csv = read_csv(dir / "paper-fig4.csv");
  const Table2 p;
  const double U[3] = {6.0, -4.0, 2.0};
  for (int j = 0; j < 3; ++j) {
    const double w = bare_drive_steady_speed_rad_s(p, U[j]);
    EXPECT_NEAR(csv.rows.back()[csv.col(joint_column("qd", j, "_rad_s"))], w, 0.005 * std::abs(w)) << j;
  }
}

TEST(LlrrSimRun, Fig5HangingStartsHangingWithTheHipDriveOnly) {
  const auto dir = fresh_dir("fig5h");
  const CliResult r = run_llrr_sim(cat({"run --scenario paper-fig5-hanging --duration 0.5 --out ", dir.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Csv csv = read_csv(dir / "paper-fig5-hanging.csv");
  EXPECT_NEAR(csv.rows.front()[csv.col("q1_rad")], -std::numbers::pi / 2.0, 1e-9);
  EXPECT_EQ(csv.rows.front()[csv.col("q2_rad")], 0.0);
  for (const auto& row : csv.rows) {
    ASSERT_EQ(row[csv.col("u1_V")], 10.0);
    ASSERT_EQ(row[csv.col("u2_V")], 0.0);
    ASSERT_EQ(row[csv.col("u3_V")], 0.0);
  }
  // Driven forward, the hip has risen from hanging.
  EXPECT_GT(csv.rows.back()[csv.col("q1_rad")], -std::numbers::pi / 2.0 + 0.05);
  EXPECT_TRUE(starts_with_png_magic(dir / "paper-fig5-hanging.png"));
}

TEST(LlrrSimRun, PassiveLinksConserveEnergy) {
  const auto dir = fresh_dir("passive");
  const CliResult r = run_llrr_sim(cat({"run --scenario passive --out ", dir.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("energy drift"), std::string::npos) << r.out;
  const Csv csv = read_csv(dir / "passive.csv");
  ASSERT_EQ(csv.rows.size(), 5001u);  // default 5 s
  const Table2 p;
  const auto state = [&](const std::vector<double>& row, const char* prefix, const char* suffix) {
    return V3{row[csv.col(joint_column(prefix, 0, suffix))], row[csv.col(joint_column(prefix, 1, suffix))],
              row[csv.col(joint_column(prefix, 2, suffix))]};
  };
  const V3 q0 = state(csv.rows.front(), "q", "_rad");
  EXPECT_NEAR(q0[0], 0.3, 1e-12);
  EXPECT_NEAR(q0[1], -0.2, 1e-12);
  EXPECT_NEAR(q0[2], 0.1, 1e-12);
  const double e0 = potential_energy_J(p, q0);
  double max_drift = 0.0, peak_ke = 0.0;
  for (const auto& row : csv.rows) {
    const V3 q = state(row, "q", "_rad"), qd = state(row, "qd", "_rad_s");
    const double ke = kinetic_energy_J(p, q, qd);
    peak_ke = std::max(peak_ke, ke);
    max_drift = std::max(max_drift, std::abs(ke + potential_energy_J(p, q) - e0));
    ASSERT_EQ(row[csv.col("i1_A")], 0.0);
    ASSERT_EQ(row[csv.col("u1_V")], 0.0);
  }
  // Released near horizontal, the leg swings through tens of joules.
  EXPECT_GT(peak_ke, 10.0);
  // RK4 at 0.1 ms and 10-digit CSV values: drift well below a millionth of the energy swung.
  EXPECT_LT(max_drift / peak_ke, 1e-6) << "max |E-E0| = " << max_drift << " J";
}

}  // namespace
}  // namespace llrr::test
