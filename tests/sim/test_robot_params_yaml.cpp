// Robot descriptions: the board files hold the paper's values; every kind of bad file is
// refused with a message that names the file, the key, the value and the allowed range.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "sim/params/robot_params_yaml.h"

namespace llrr::sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

void expect_table2(const RobotParams& p) {
  const double m[] = {3.2, 3.1, 0.25}, l[] = {0.4, 0.48, 0.33}, a[] = {0.2, 0.24, 0.165};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_DOUBLE_EQ(p.links[j].mass_kg, m[j]);
    EXPECT_DOUBLE_EQ(p.links[j].length_m, l[j]);
    EXPECT_DOUBLE_EQ(p.links[j].com_m, a[j]);
    const DriveParams& d = p.drives[j];
    EXPECT_DOUBLE_EQ(d.static_friction_Nm, 0.9);
    EXPECT_DOUBLE_EQ(d.coulomb_friction_Nm, 0.8);
    EXPECT_DOUBLE_EQ(d.viscous_friction_Nm_s, 1.2);
    EXPECT_DOUBLE_EQ(d.torque_constant_Nm_A, 0.08);
    EXPECT_DOUBLE_EQ(d.back_emf_V_s, 0.287);
    EXPECT_DOUBLE_EQ(d.inductance_H, 0.0026);
    EXPECT_DOUBLE_EQ(d.resistance_Ohm, 1.2);
    EXPECT_DOUBLE_EQ(d.rotor_inertia_kg_m2, 0.000025);
    EXPECT_DOUBLE_EQ(d.gear_ratio, 19.0);
  }
  EXPECT_DOUBLE_EQ(p.gravity_m_s2[0], 0.0);
  EXPECT_DOUBLE_EQ(p.gravity_m_s2[1], -9.81);
}

TEST(RobotParamsYaml, StructDefaultsAreTable2) { expect_table2(RobotParams{}); }

TEST(RobotParamsYaml, BoardFilesHoldTable2) {
  for (const char* board : {"sim", "vcan-bench", "llrr-controller"}) {
    SCOPED_TRACE(board);
    const RobotParams p = load_robot_params(std::string(LLRR_SOURCE_DIR) + "/boards/" + board + "/robot.yaml");
    expect_table2(p);
    EXPECT_DOUBLE_EQ(p.stiction_velocity_band_rad_s, 0.01);
  }
}

class RobotYamlFile : public ::testing::Test {
 protected:
  std::string write(const std::string& text) {
    const fs::path dir = fs::path(::testing::TempDir()) / "llrr_robot_yaml";
    fs::create_directories(dir);
    path_ = (dir / (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".yaml")).string();
    std::ofstream(path_) << text;
    return path_;
  }
  // The error message of loading `text`, or "" if it loaded.
  std::string error_of(const std::string& text) {
    try {
      load_robot_params(write(text));
    } catch (const yaml::ConfigError& e) {
      return e.what();
    }
    return "";
  }
  std::string path_;
};

TEST_F(RobotYamlFile, OverridesAndDefaults) {
  const RobotParams p = load_robot_params(write(R"(
links:
  knee: {mass_kg: 4.0, com_m: 0.1}
drives:
  defaults: {gear_ratio: 50}
  ankle: {resistance_Ohm: 2.5}
gravity_m_s2: [1.0, -9.0]
)"));
  EXPECT_DOUBLE_EQ(p.links[1].mass_kg, 4.0);
  EXPECT_DOUBLE_EQ(p.links[1].com_m, 0.1);
  EXPECT_DOUBLE_EQ(p.links[1].length_m, 0.48);
  EXPECT_DOUBLE_EQ(p.links[0].mass_kg, 3.2);
  for (const auto& d : p.drives) EXPECT_DOUBLE_EQ(d.gear_ratio, 50.0);
  EXPECT_DOUBLE_EQ(p.drives[2].resistance_Ohm, 2.5);
  EXPECT_DOUBLE_EQ(p.drives[1].resistance_Ohm, 1.2);
  EXPECT_DOUBLE_EQ(p.gravity_m_s2[0], 1.0);
}

TEST_F(RobotYamlFile, NegativeMass) {
  const std::string e = error_of("links: {hip: {mass_kg: -3.2}}\n");
  EXPECT_THAT(e, HasSubstr(path_));
  EXPECT_THAT(e, HasSubstr("links.hip.mass_kg = -3.2"));
  EXPECT_THAT(e, HasSubstr("allowed (0, 500] kg"));
}

TEST_F(RobotYamlFile, ZeroLength) {
  const std::string e = error_of("links: {knee: {length_m: 0}}\n");
  EXPECT_THAT(e, HasSubstr(path_));
  EXPECT_THAT(e, HasSubstr("links.knee.length_m = 0"));
  EXPECT_THAT(e, HasSubstr("allowed (0, 5] m"));
}

TEST_F(RobotYamlFile, ComBeyondLength) {
  const std::string e = error_of("links: {ankle: {length_m: 0.33, com_m: 0.4}}\n");
  EXPECT_THAT(e, HasSubstr("links.ankle.com_m = 0.4"));
  EXPECT_THAT(e, HasSubstr("allowed [0, length_m = 0.33] m"));
}

TEST_F(RobotYamlFile, NegativeCom) {
  EXPECT_THAT(error_of("links: {ankle: {com_m: -0.01}}\n"), HasSubstr("links.ankle.com_m = -0.01: out of range"));
}

TEST_F(RobotYamlFile, NonPositiveResistanceAndInductance) {
  EXPECT_THAT(error_of("drives: {hip: {resistance_Ohm: 0}}\n"),
              HasSubstr("drives.hip.resistance_Ohm = 0: out of range, allowed (0, 1000] Ohm"));
  EXPECT_THAT(error_of("drives: {defaults: {inductance_H: -1e-3}}\n"),
              HasSubstr("drives.defaults.inductance_H = -1e-3: out of range, allowed (0, 10] H"));
}

TEST_F(RobotYamlFile, StaticBelowCoulomb) {
  EXPECT_THAT(error_of("drives: {knee: {static_friction_Nm: 0.5}}\n"),
              HasSubstr("drives.knee.static_friction_Nm = 0.5: out of range, allowed [coulomb_friction_Nm = 0.8"));
}

TEST_F(RobotYamlFile, NonFinite) {
  for (const char* v : {"nan", ".nan", "inf", "-.inf", ".Inf"}) {
    SCOPED_TRACE(v);
    const std::string e = error_of(std::string("links: {hip: {mass_kg: ") + v + "}}\n");
    EXPECT_THAT(e, HasSubstr("links.hip.mass_kg = " + std::string(v)));
    EXPECT_THAT(e, HasSubstr("must be a finite number"));
  }
  EXPECT_THAT(error_of("gravity_m_s2: [0, .nan]\n"), HasSubstr("gravity_m_s2[1] = .nan: must be a finite number"));
}

TEST_F(RobotYamlFile, UnknownKeys) {
  EXPECT_THAT(error_of("links: {hip: {mass: 3.2}}\n"), HasSubstr("links.hip.mass: unknown key"));
  EXPECT_THAT(error_of("links: {thigh: {mass_kg: 3.2}}\n"), HasSubstr("links.thigh: unknown key"));
  EXPECT_THAT(error_of("drives: {hip: {gear: 19}}\n"), HasSubstr("drives.hip.gear: unknown key"));
  EXPECT_THAT(error_of("gravity: [0, -9.81]\n"), HasSubstr(path_ + ":1:1: gravity: unknown key"));
}

TEST_F(RobotYamlFile, WrongTypes) {
  EXPECT_THAT(error_of("links: {hip: {mass_kg: heavy}}\n"), HasSubstr("links.hip.mass_kg = heavy: expected a number"));
  EXPECT_THAT(error_of("links: {hip: {mass_kg: [1, 2]}}\n"), HasSubstr("links.hip.mass_kg = <sequence>: expected a number"));
  EXPECT_THAT(error_of("links: [1, 2, 3]\n"), HasSubstr("links = <sequence>: expected a map"));
  EXPECT_THAT(error_of("gravity_m_s2: -9.81\n"), HasSubstr("gravity_m_s2 = -9.81: expected a list of 2 numbers"));
  EXPECT_THAT(error_of("gravity_m_s2: [0, -9.81, 0]\n"), HasSubstr("expected a list of 2 numbers"));
}

TEST_F(RobotYamlFile, OutOfRangeGravityAndBand) {
  EXPECT_THAT(error_of("gravity_m_s2: [0, -981]\n"),
              HasSubstr("gravity_m_s2[1] = -981: out of range, allowed [-100, 100] m/s^2"));
  EXPECT_THAT(error_of("stiction_velocity_band_rad_s: 0\n"),
              HasSubstr("stiction_velocity_band_rad_s = 0: out of range, allowed (0, 10] rad/s"));
}

TEST_F(RobotYamlFile, MalformedYaml) {
  const std::string e = error_of("links: {hip: {mass_kg: 3.2}\n");
  EXPECT_THAT(e, HasSubstr(path_ + ":"));
  EXPECT_THAT(e, HasSubstr("malformed YAML"));
}

TEST(RobotParamsYamlMissing, MissingFile) {
  try {
    load_robot_params("/nonexistent/robot.yaml");
    FAIL() << "loaded a missing file";
  } catch (const yaml::ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("/nonexistent/robot.yaml: cannot open file"));
  }
}

TEST(RobotParamsYamlEmbedded, VisitorReadsASectionOfALargerFile) {
  auto board = yaml::ConfigReader::load_string("name: bench\nrobot:\n  links: {hip: {mass_kg: 5}}\n", "board.yaml");
  std::string name;
  board.text("name", name);
  RobotParams p;
  auto robot = board.child("robot");
  visit_robot_params(robot, p);
  robot.finish();
  board.finish();
  EXPECT_DOUBLE_EQ(p.links[0].mass_kg, 5.0);
  auto bad = yaml::ConfigReader::load_string("robot:\n  links: {hip: {mass_kg: 0}}\n", "board.yaml");
  auto bad_robot = bad.child("robot");
  EXPECT_THROW(visit_robot_params(bad_robot, p), yaml::ConfigError);
  try {
    visit_robot_params(bad_robot, p);
  } catch (const yaml::ConfigError& e) {
    EXPECT_THAT(std::string(e.what()), HasSubstr("board.yaml:2:26: robot.links.hip.mass_kg = 0"));
  }
}

}  // namespace
}  // namespace llrr::sim
