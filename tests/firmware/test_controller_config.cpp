// make_controller and visit_controller_config: names, errors, keys.
#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "firmware/control/controller_factory.h"
#include "firmware/estimation/estimator_config.h"
#include "sim/yaml/config_reader.h"

namespace llrr::firmware {
namespace {

using sim::yaml::ConfigError;
using sim::yaml::ConfigReader;

TEST(ControllerFactory, BuildsEachControllerByName) {
  const ControllerConfig cfg;
  const sim::RobotParams p;
  for (const char* name : {"pid", "computed-torque", "impedance"}) {
    const auto c = make_controller(name, cfg, p);
    ASSERT_NE(c, nullptr);
    EXPECT_STREQ(c->name(), name);
  }
}

TEST(ControllerFactory, UnknownNameThrowsWithTheName) {
  try {
    make_controller("lqr", ControllerConfig{}, sim::RobotParams{});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("\"lqr\""), std::string::npos) << m;
    EXPECT_NE(m.find("computed-torque"), std::string::npos) << m;
  }
}

TEST(ControllerFactory, SupplyVoltageReachesTheController) {
  ControllerConfig cfg;
  cfg.supply_V = 12.0;
  const auto c = make_controller("pid", cfg, sim::RobotParams{});
  Reference r;
  r.q_rad = Vec3(1.0, 1.0, 1.0);
  EXPECT_EQ(c->update(JointState{}, r, 1e-3).voltage_V[0], 12.0);
}

TEST(ControllerConfigVisitor, LoadsKeys) {
  auto root = ConfigReader::load_string(R"(
controller:
  type: impedance
  supply_V: 36
  pid: {kp_V_rad: [1, 2, 3], derivative: measurement, anti_windup_gain_1_s: 5}
  computed_torque: {kd_1_s: [10, 20, 30], current_loop: true, friction_compensation: 0.5}
  impedance: {stiffness_Nm_rad: [10, 20, 30], guidance_percent: 40, back_emf_compensation: 0.25}
)",
                                        "board.yaml");
  ControllerConfig c;
  auto r = root.child("controller");
  visit_controller_config(r, c);
  EXPECT_EQ(c.type, "impedance");
  EXPECT_EQ(c.supply_V, 36.0);
  EXPECT_EQ(c.pid.kp_V_rad[2], 3.0);
  EXPECT_EQ(c.pid.derivative, PidConfig::Derivative::kOnMeasurement);
  EXPECT_EQ(c.pid.anti_windup_gain_1_s, 5.0);
  EXPECT_EQ(c.pid.ki_V_rad_s, PidConfig{}.ki_V_rad_s);  // absent: default kept
  EXPECT_EQ(c.computed_torque.kd_1_s[1], 20.0);
  EXPECT_TRUE(c.computed_torque.current_loop);
  EXPECT_EQ(c.computed_torque.friction_compensation, 0.5);
  EXPECT_EQ(c.impedance.stiffness_Nm_rad[0], 10.0);
  EXPECT_EQ(c.impedance.guidance_percent, 40.0);
  EXPECT_EQ(c.impedance.back_emf_compensation, 0.25);
}

std::string load_error(const std::string& yaml) {
  auto root = ConfigReader::load_string(yaml, "board.yaml");
  ControllerConfig c;
  auto r = root.child("controller");
  try {
    visit_controller_config(r, c);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ControllerConfigVisitor, ErrorsNameFileKeyValueAndRange) {
  std::string m = load_error("controller:\n  pid: {kp_V_rad: [1, -2, 3]}\n");
  EXPECT_NE(m.find("board.yaml"), std::string::npos) << m;
  EXPECT_NE(m.find("controller.pid.kp_V_rad[1]"), std::string::npos) << m;
  EXPECT_NE(m.find("-2"), std::string::npos) << m;
  EXPECT_NE(m.find("allowed [0, 10000]"), std::string::npos) << m;
  m = load_error("controller:\n  impedance: {stifness_Nm_rad: [1, 2, 3]}\n");
  EXPECT_NE(m.find("controller.impedance.stifness_Nm_rad"), std::string::npos) << m;
  EXPECT_NE(m.find("unknown key"), std::string::npos) << m;
  m = load_error("controller:\n  type: lqr\n");
  EXPECT_NE(m.find("controller.type"), std::string::npos) << m;
  m = load_error("controller:\n  supply_V: 100\n");
  EXPECT_NE(m.find("allowed [1, 60] V"), std::string::npos) << m;
}

TEST(EstimatorConfigVisitor, LoadsAndChecks) {
  auto root = ConfigReader::load_string(
      "estimator: {zero_offset_counts: [10, -20, 2147483647], direction: [1, -1, 1], velocity_bandwidth_Hz: 40}\n",
      "board.yaml");
  EstimatorConfig c;
  auto r = root.child("estimator");
  visit_estimator_config(r, c);
  EXPECT_EQ(c.zero_offset_counts[2], 2147483647);
  EXPECT_EQ(c.direction[1], -1);
  EXPECT_EQ(c.velocity_bandwidth_Hz, 40.0);
  auto bad = ConfigReader::load_string("estimator: {direction: [1, 0, 1]}\n", "board.yaml");
  auto rb = bad.child("estimator");
  EXPECT_THROW(visit_estimator_config(rb, c), ConfigError);
  auto bad2 = ConfigReader::load_string("estimator: {zero_offset_counts: [1.5, 0, 1]}\n", "board.yaml");
  auto rb2 = bad2.child("estimator");
  EXPECT_THROW(visit_estimator_config(rb2, c), ConfigError);
}

}  // namespace
}  // namespace llrr::firmware
