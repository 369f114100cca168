// `llrr-sim dynamics`: JSON shape, exact 17-digit round trip, and agreement with a model
// derived independently from the physics.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <regex>

#include "cli_support.h"
#include "independent_model.h"
#include "sim/dynamics/rigid_model.h"

namespace llrr::test {
namespace {

using nlohmann::json;

json dynamics_at(const std::string& q, const std::string& qd) {
  const CliResult r = run_llrr_sim(cat({"dynamics --q=", q, " --qd=", qd}));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return json::parse(r.out);
}

TEST(LlrrSimDynamics, PrintsOneObjectWithMatrixAndTwoVectors) {
  const json j = dynamics_at("0.3,-0.2,0.1", "0.5,-1,2");
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.size(), 3u);
  ASSERT_TRUE(j.contains("M") && j.contains("C_qd") && j.contains("G"));
  ASSERT_TRUE(j["M"].is_array());
  ASSERT_EQ(j["M"].size(), 3u);
  for (const auto& row : j["M"]) {
    ASSERT_TRUE(row.is_array());
    ASSERT_EQ(row.size(), 3u);
    for (const auto& x : row) EXPECT_TRUE(x.is_number_float());
  }
  for (const char* key : {"C_qd", "G"}) {
    ASSERT_TRUE(j[key].is_array()) << key;
    ASSERT_EQ(j[key].size(), 3u) << key;
  }
}

TEST(LlrrSimDynamics, NumbersRoundTripExactlyToTheLibrary) {
  const sim::Vec3 q(0.3, -0.2, 0.1), qd(0.5, -1.0, 2.0);
  const sim::RigidModel model{sim::RobotParams{}};
  sim::RigidTerms t;
  model.compute(q, qd, t);
  const json j = dynamics_at("0.3,-0.2,0.1", "0.5,-1,2");
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) EXPECT_EQ(j["M"][r][c].get<double>(), t.M(r, c)) << r << "," << c;
    EXPECT_EQ(j["C_qd"][r].get<double>(), t.C_qd[r]) << r;
    EXPECT_EQ(j["G"][r].get<double>(), t.G[r]) << r;
  }
}

TEST(LlrrSimDynamics, PrintsEveryNumberWithSeventeenSignificantDigits) {
  const CliResult r = run_llrr_sim("dynamics --q 0.3,0.2,0.1 --qd 0.4,0.5,0.6");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Each number token must be exactly what "%.17g" makes of its value; shortest round-trip
  // printing (nlohmann's dump) would give 1.2 where "%.17g" gives 1.2 only if exact.
  const std::regex number(R"(-?[0-9][0-9.eE+\-]*)");
  int count = 0, long_tokens = 0;
  for (auto it = std::sregex_iterator(r.out.begin(), r.out.end(), number); it != std::sregex_iterator(); ++it) {
    const std::string token = it->str();
    char expect[40];
    std::snprintf(expect, sizeof expect, "%.17g", std::stod(token));
    EXPECT_EQ(token, expect);
    ++count;
    if (token.size() >= 17) ++long_tokens;
  }
  EXPECT_EQ(count, 15);
  EXPECT_GE(long_tokens, 10) << r.out;  // generic values need all 17 digits
}

TEST(LlrrSimDynamics, MatchesHandComputationAtTheHorizontalRestPose) {
  const json j = dynamics_at("0,0,0", "0,0,0");
  // Table 2 and g = 9.81 m/s^2; every link along +x, so each COM's lever arm is its x.
  const double g = 9.81, m1 = 3.2, m2 = 3.1, m3 = 0.25;
  const double l1 = 0.40, l2 = 0.48, l3 = 0.33, a1 = 0.20, a2 = 0.24, a3 = 0.165;
  EXPECT_NEAR(j["G"][0].get<double>(), g * (m1 * a1 + m2 * (l1 + a2) + m3 * (l1 + l2 + a3)), 1e-12);
  EXPECT_NEAR(j["G"][1].get<double>(), g * (m2 * a2 + m3 * (l2 + a3)), 1e-12);
  EXPECT_NEAR(j["G"][2].get<double>(), g * m3 * a3, 1e-12);
  EXPECT_NEAR(j["M"][2][2].get<double>(), m3 * a3 * a3 + m3 * l3 * l3 / 12.0, 1e-12);
  // M22: link 2 about the knee plus link 3 at distance l2 + a3.
  EXPECT_NEAR(j["M"][1][1].get<double>(),
              m2 * a2 * a2 + m2 * l2 * l2 / 12.0 + m3 * (l2 + a3) * (l2 + a3) + m3 * l3 * l3 / 12.0, 1e-12);
  EXPECT_NEAR(j["M"][0][0].get<double>(),
              m1 * a1 * a1 + m1 * l1 * l1 / 12.0 + m2 * (l1 + a2) * (l1 + a2) + m2 * l2 * l2 / 12.0 +
                  m3 * (l1 + l2 + a3) * (l1 + l2 + a3) + m3 * l3 * l3 / 12.0,
              1e-12);
  for (int i = 0; i < 3; ++i) EXPECT_EQ(j["C_qd"][i].get<double>(), 0.0) << i;
}

TEST(LlrrSimDynamics, GravityVanishesHangingStraightDown) {
  const json j = dynamics_at("-1.5707963267948966,0,0", "0,0,0");
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(j["G"][i].get<double>(), 0.0, 1e-12) << i;
}

TEST(LlrrSimDynamics, AgreesWithIndependentModelAtGeneralStates) {
  const Table2 p;
  const struct {
    const char* q;
    const char* qd;
    V3 qv, qdv;
  } cases[] = {
      {"0.3,-0.2,0.1", "0.5,-1,2", {0.3, -0.2, 0.1}, {0.5, -1.0, 2.0}},
      {"-1.2,0.9,-0.4", "2,0.7,-1.5", {-1.2, 0.9, -0.4}, {2.0, 0.7, -1.5}},
      {"2.5,-1.7,1.1", "-0.3,3,0.2", {2.5, -1.7, 1.1}, {-0.3, 3.0, 0.2}},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.q);
    const json j = dynamics_at(c.q, c.qd);
    const M3 M = mass_matrix(p, c.qv);
    const V3 G = gravity_torque(p, c.qv);
    const V3 C = coriolis_qd(p, c.qv, c.qdv);
    for (int r = 0; r < 3; ++r) {
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(j["M"][r][k].get<double>(), M[r][k], 1e-12) << r << k;
      EXPECT_NEAR(j["G"][r].get<double>(), G[r], 1e-12) << r;
      // Central differences of M: truncation ~h^2, rounding ~eps/h; 1e-7 N m is far below
      // the few N m these states produce.
      EXPECT_NEAR(j["C_qd"][r].get<double>(), C[r], 1e-7) << r;
    }
  }
}

TEST(LlrrSimDynamics, UsesTheParamsFile) {
  const auto dir = fresh_dir("dyn_params");
  const auto yaml = dir / "robot.yaml";
  // A heavier, shorter foot and weaker gravity; absent keys keep Table 2.
  std::ofstream(yaml) << "links:\n  ankle: {mass_kg: 0.5, length_m: 0.30, com_m: 0.1}\n"
                         "gravity_m_s2: [0.0, -9.0]\n";
  const CliResult r = run_llrr_sim(cat({"dynamics --q 0,0,0 --qd 0,0,0 --params ", yaml.string()}));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_NEAR(j["G"][2].get<double>(), 9.0 * 0.5 * 0.1, 1e-12);
  EXPECT_NEAR(j["G"][1].get<double>(), 9.0 * (3.1 * 0.24 + 0.5 * (0.48 + 0.1)), 1e-12);
  EXPECT_NEAR(j["M"][2][2].get<double>(), 0.5 * 0.1 * 0.1 + 0.5 * 0.3 * 0.3 / 12.0, 1e-12);
}

}  // namespace
}  // namespace llrr::test
