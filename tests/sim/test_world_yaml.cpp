// World files: every shipped world loads with the numbers its comments promise, and bad
// files are refused naming FILE:LINE:COL, the key and the value.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "sim/params/robot_params_yaml.h"
#include "sim/world/plant_world.h"
#include "sim/world/world_yaml.h"

namespace llrr::sim {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr const char* kJoints[] = {"hip", "knee", "ankle"};

std::string worlds_dir() { return std::string(LLRR_SOURCE_DIR) + "/boards/sim/worlds/"; }
World shipped(const char* name) { return load_world(worlds_dir() + name + ".yaml"); }
RobotParams described() { return load_robot_params(std::string(LLRR_SOURCE_DIR) + "/boards/sim/robot.yaml"); }

TEST(WorldYaml, EveryShippedWorldLoads) {
  int n = 0;
  for (const auto& entry : fs::directory_iterator(worlds_dir())) {
    if (entry.path().extension() != ".yaml") continue;
    SCOPED_TRACE(entry.path().string());
    const World w = load_world(entry.path().string());
    EXPECT_EQ(w.path, entry.path().string());
    EXPECT_FALSE(w.description.empty());
    // Every world but the supine and seated boards' has the reference patient; there the robot alone.
    EXPECT_EQ(w.patient.present, entry.path().stem() != "supine-robot" && entry.path().stem() != "seated-robot");
    ++n;
  }
  EXPECT_EQ(n, 10);  // nominal + the seven harder ones + supine-robot + seated-robot
}

// The stops sit 3 deg beyond each hard limit of the sim board (read here from board.yaml).
TEST(WorldYaml, NominalIsTheReferencePatientWithStopsBeyondTheHardLimits) {
  const World w = shipped("nominal");
  EXPECT_EQ(fs::path(w.robot_file), fs::path(std::string(LLRR_SOURCE_DIR) + "/boards/sim/robot.yaml").lexically_normal());
  const RobotParams r = described();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(w.robot.drives[j].resistance_Ohm, r.drives[j].resistance_Ohm);
    EXPECT_EQ(w.robot.links[j].mass_kg, r.links[j].mass_kg);
  }
  EXPECT_DOUBLE_EQ(w.patient.height_m, 1.75);
  EXPECT_DOUBLE_EQ(w.patient.mass_kg, 75.0);
  EXPECT_EQ(w.patient.sex, Sex::kMale);
  EXPECT_DOUBLE_EQ(w.patient.leg_mass_scale, 1.0);
  const YAML::Node board = YAML::LoadFile(std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml");
  for (std::size_t j = 0; j < kJointCount; ++j) {
    SCOPED_TRACE(kJoints[j]);
    const YAML::Node lim = board["limits"][kJoints[j]];
    EXPECT_TRUE(w.end_stops[j].present);
    EXPECT_NEAR(w.end_stops[j].min_rad, (lim["hard_min_deg"].as<double>() - 3.0) * kDeg, 1e-12);
    EXPECT_NEAR(w.end_stops[j].max_rad, (lim["hard_max_deg"].as<double>() + 3.0) * kDeg, 1e-12);
    EXPECT_DOUBLE_EQ(w.end_stops[j].stiffness_Nm_rad, 3000.0);
    EXPECT_FALSE(w.patient.spasticity[j].present);
    EXPECT_EQ(w.joint_sensors[j].bits, 14);
    EXPECT_EQ(w.joint_sensors[j].noise_rad, 0.0);
    EXPECT_EQ(w.encoder_start_counts[j], 0);
    EXPECT_DOUBLE_EQ(w.thermal[j].thermal_resistance_K_W, 3.0);
  }
  EXPECT_TRUE(w.start.given);
  EXPECT_FALSE(w.start.random);
  EXPECT_NEAR(w.start.q_rad[0], -90.0 * kDeg, 1e-12);
  EXPECT_NEAR(w.start.q_rad[1], 0.0, 1e-12);
  EXPECT_NEAR(w.start.q_rad[2], 90.0 * kDeg, 1e-12);
}

TEST(WorldYaml, HarderWorldsChangeWhatTheirNamesSay) {
  const RobotParams r = described();
  const World hot = shipped("hot-motors"), hi = shipped("high-friction"), lo = shipped("low-friction");
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const DriveParams& d = r.drives[j];
    EXPECT_DOUBLE_EQ(hot.robot.drives[j].resistance_Ohm, 1.3 * d.resistance_Ohm);
    EXPECT_DOUBLE_EQ(hot.robot.drives[j].back_emf_V_s, 0.9 * d.back_emf_V_s);
    EXPECT_DOUBLE_EQ(hot.robot.drives[j].torque_constant_Nm_A, d.torque_constant_Nm_A);
    EXPECT_DOUBLE_EQ(hot.robot.drives[j].coulomb_friction_Nm, d.coulomb_friction_Nm);
    for (const auto& [w, s] : {std::pair{&hi, 2.0}, std::pair{&lo, 0.5}}) {
      EXPECT_DOUBLE_EQ(w->robot.drives[j].static_friction_Nm, s * d.static_friction_Nm);
      EXPECT_DOUBLE_EQ(w->robot.drives[j].coulomb_friction_Nm, s * d.coulomb_friction_Nm);
      EXPECT_DOUBLE_EQ(w->robot.drives[j].viscous_friction_Nm_s, s * d.viscous_friction_Nm_s);
      EXPECT_DOUBLE_EQ(w->robot.drives[j].resistance_Ohm, d.resistance_Ohm);
    }
  }
  EXPECT_DOUBLE_EQ(shipped("heavy-leg").patient.leg_mass_scale, 1.3);
  EXPECT_DOUBLE_EQ(shipped("light-leg").patient.leg_mass_scale, 0.7);

  const World weak = shipped("weak-joint-sensor");
  const double offsets[] = {0.3, -0.3, 0.3};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_NEAR(weak.joint_sensors[j].noise_rad, 0.05 * kDeg, 1e-15);
    EXPECT_NEAR(weak.joint_sensors[j].offset_error_rad, offsets[j] * kDeg, 1e-15);
    EXPECT_EQ(weak.joint_sensors[j].bits, 14);  // the per-joint maps keep the defaults
  }

  // cpm-knee's minimum-jerk sweep at a 30 deg/s mean peaks at 1.875 x 30 deg/s: above the
  // knee's threshold, which a 20 deg/s mean stays below.
  const World sp = shipped("spastic");
  const SpasticityParams& knee = sp.patient.spasticity[1];
  EXPECT_FALSE(sp.patient.spasticity[0].present);
  EXPECT_TRUE(knee.present);
  EXPECT_TRUE(sp.patient.spasticity[2].present);
  EXPECT_EQ(knee.stretch, StretchDirection::kDecreasing);  // knee flexion stretches the quadriceps
  EXPECT_EQ(sp.patient.spasticity[2].stretch, StretchDirection::kIncreasing);
  EXPECT_LT(knee.threshold_rad_s, 1.875 * 30.0 * kDeg);
  EXPECT_GT(knee.threshold_rad_s, 1.875 * 20.0 * kDeg);
}

TEST(WorldYaml, PlantRobotParamsAttachTheLeg) {
  World w = shipped("heavy-leg");
  const RobotParams expected = with_leg(w.robot, leg_segments(1.75, 75.0, Sex::kMale), 1.3);
  const RobotParams got = plant_robot_params(w);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(got.links[j].mass_kg, expected.links[j].mass_kg);
    EXPECT_EQ(got.links[j].com_m, expected.links[j].com_m);
    EXPECT_EQ(got.links[j].inertia_com_kg_m2, expected.links[j].inertia_com_kg_m2);
    EXPECT_GT(got.links[j].mass_kg, w.robot.links[j].mass_kg);
  }
  w.patient.present = false;
  const RobotParams bare = plant_robot_params(w);
  for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_EQ(bare.links[j].mass_kg, w.robot.links[j].mass_kg);
}

TEST(WorldYaml, EnvironmentCarriesTheWorld) {
  const World w = shipped("spastic");
  const PlantEnvironment env = environment_from(w);
  EXPECT_TRUE(env.has_end_stops);
  EXPECT_TRUE(env.has_thermal);
  EXPECT_TRUE(env.has_patient);
  EXPECT_EQ(env.end_stops[1].max_rad, w.end_stops[1].max_rad);
  EXPECT_EQ(env.spasticity[1].threshold_rad_s, w.patient.spasticity[1].threshold_rad_s);
  EXPECT_EQ(env.passive[2].rom_max_rad, w.patient.passive[2].rom_max_rad);
  const PlantEnvironment none{};
  EXPECT_FALSE(none.has_end_stops || none.has_thermal || none.has_patient);
}

TEST(WorldYaml, RandomStartIsSeededAndWithinRange) {
  StartPose s;
  s.random = true;
  s.seed = 7;
  s.range_rad = 10.0 * kDeg;
  const std::array<double, kJointCount> neutral{-90.0 * kDeg, 0.0, 90.0 * kDeg};
  const auto a = start_q_rad(s, neutral), b = start_q_rad(s, neutral);
  EXPECT_EQ(a, b);
  s.seed = 8;
  EXPECT_NE(start_q_rad(s, neutral), a);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_LE(std::fabs(a[j] - neutral[j]), s.range_rad);
    EXPECT_NE(a[j], neutral[j]);
  }
  StartPose fixed;
  fixed.given = true;
  fixed.q_rad = {0.1, 0.2, 0.3};
  EXPECT_EQ(start_q_rad(fixed, neutral), fixed.q_rad);
  EXPECT_EQ(start_q_rad(StartPose{}, neutral), neutral);
}

// ---- bad files ----

class WorldYamlFile : public ::testing::Test {
 protected:
  // Writes `text` next to a copy of the sim robot description (robot.yaml in the same folder).
  std::string write(const std::string& text) {
    const fs::path dir = fs::path(::testing::TempDir()) / "llrr_world_yaml";
    fs::create_directories(dir);
    fs::copy_file(std::string(LLRR_SOURCE_DIR) + "/boards/sim/robot.yaml", dir / "robot.yaml",
                  fs::copy_options::overwrite_existing);
    path_ = (dir / (std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) + ".yaml")).string();
    std::ofstream(path_) << text;
    return path_;
  }
  std::string error_of(const std::string& text) {
    try {
      load_world(write(text));
    } catch (const yaml::ConfigError& e) {
      return e.what();
    }
    return "";
  }
  std::string path_;
};

TEST_F(WorldYamlFile, MinimalFileLoadsWithoutPatientOrStops) {
  const World w = load_world(write("robot: robot.yaml\n"));
  EXPECT_FALSE(w.patient.present);
  for (const auto& s : w.end_stops) EXPECT_FALSE(s.present);
  EXPECT_FALSE(environment_from(w).has_end_stops);
  EXPECT_FALSE(w.start.given);
}

TEST_F(WorldYamlFile, UnknownKeyNamesLineColumnAndPath) {
  const std::string e = error_of("robot: robot.yaml\npatient:\n  height_m: 1.8\n  heigth_m: 1.7\n");
  EXPECT_THAT(e, HasSubstr(path_ + ":4:3: patient.heigth_m: unknown key"));
}

TEST_F(WorldYamlFile, OutOfRangeValueNamesKeyValueAndRange) {
  const std::string e = error_of("robot: robot.yaml\nthermal:\n  knee: {thermal_resistance_K_W: -2}\n");
  EXPECT_THAT(e, HasSubstr(path_ + ":3:34: thermal.knee.thermal_resistance_K_W = -2: out of range, allowed (0, 100] K/W"));
}

TEST_F(WorldYamlFile, EndStopsMustBeOrdered) {
  const std::string e = error_of("robot: robot.yaml\nend_stops:\n  ankle: {min_deg: 128, max_deg: 52}\n");
  EXPECT_THAT(e, HasSubstr(path_ + ":3:34: end_stops.ankle.max_deg = 52: must exceed min_deg = 128 deg"));
}

TEST_F(WorldYamlFile, EndStopNeedsBothLimits) {
  const std::string e = error_of("robot: robot.yaml\nend_stops:\n  hip: {min_deg: -108}\n");
  EXPECT_THAT(e, HasSubstr(path_ + ":3:8: end_stops.hip.max_deg = <missing>: required key"));
}

TEST_F(WorldYamlFile, MissingRobotIsRefused) {
  const std::string e = error_of("noise_seed: 3\n");
  EXPECT_THAT(e, HasSubstr(path_ + ":1:1: robot = <missing>"));
}

TEST_F(WorldYamlFile, RefusedRobotFileNamesTheWorldsKey) {
  const std::string e = error_of("robot:\n  file: nowhere.yaml\n");
  EXPECT_THAT(e, HasSubstr(path_ + ":2:9: robot.file = nowhere.yaml: robot file"));
  EXPECT_THAT(e, HasSubstr("nowhere.yaml' refused"));
}

TEST_F(WorldYamlFile, DriveScalesMustBePositive) {
  const std::string e = error_of("robot:\n  file: robot.yaml\n  drives:\n    knee: {friction_scale: 0}\n");
  EXPECT_THAT(e, HasSubstr(path_ + ":4:28: robot.drives.knee.friction_scale = 0: out of range, allowed (0, 10]"));
}

TEST_F(WorldYamlFile, EffortListsMustMatchAndTimesMustNotGoBack) {
  std::string e = error_of(
      "robot: robot.yaml\npatient:\n  effort:\n    knee: {time_s: [0, 1, 2], torque_Nm: [0, 1]}\n");
  EXPECT_THAT(e, HasSubstr(path_ + ":4:42: patient.effort.knee.torque_Nm = <2 values>: expected as many values as time_s (3)"));
  e = error_of("robot: robot.yaml\npatient:\n  effort:\n    knee: {time_s: [0, 2, 1], torque_Nm: [0, 1, 2]}\n");
  EXPECT_THAT(e, HasSubstr(path_ + ":4:27: patient.effort.knee.time_s[2] = 1: must not be below the previous point 2"));
  e = error_of(
      "robot: robot.yaml\npatient:\n  effort:\n    hip:\n      phase: {period_s: 2, phase_pct: [0, 100], torque_Nm: [1, 2]}\n");
  EXPECT_THAT(e, HasSubstr(path_ + ":5:43: patient.effort.hip.phase.phase_pct[1] = 100: out of range"));
}

TEST_F(WorldYamlFile, StartPoseEitherFixedOrRandom) {
  std::string e = error_of("robot: robot.yaml\nstart_q_deg: [-90, 0, 90]\nstart_random: {seed: 3, range_deg: 5}\n");
  EXPECT_THAT(e, HasSubstr(path_ + ":3:15: start_random = <map>: give either start_q_deg or start_random"));
  e = error_of("robot: robot.yaml\nstart_q_deg: [-90, 0]\n");
  EXPECT_THAT(e, HasSubstr(path_ + ":2:14: start_q_deg = <sequence>: expected a list of 3 numbers"));
}

TEST_F(WorldYamlFile, JointSensorOffsetWithinItsResolution) {
  const std::string e = error_of("robot: robot.yaml\njoint_sensors:\n  defaults: {bits: 12, zero_offset_counts: 4096}\n");
  EXPECT_THAT(e, HasSubstr(path_ + ":3:44: joint_sensors.defaults.zero_offset_counts = 4096: out of range, allowed [0, 4095]"));
}

TEST_F(WorldYamlFile, EncoderStartCountsAreIntegers) {
  const std::string e = error_of("robot: robot.yaml\nencoders: {start_counts: [0, 12.5, 3]}\n");
  EXPECT_THAT(e, HasSubstr(path_ + ":2:30: encoders.start_counts[1] = 12.5: expected an integer"));
}

TEST_F(WorldYamlFile, SexAndStretchDirectionAreChoices) {
  std::string e = error_of("robot: robot.yaml\npatient: {sex: other}\n");
  EXPECT_THAT(e, HasSubstr(path_ + ":2:16: patient.sex = other: allowed values: female, male"));
  e = error_of("robot: robot.yaml\npatient:\n  spasticity:\n    knee: {stretch_direction: up}\n");
  EXPECT_THAT(e, HasSubstr("patient.spasticity.knee.stretch_direction = up: allowed values: both, increasing, decreasing"));
}

TEST_F(WorldYamlFile, SpasticityAndEffortRoundTrip) {
  const World w = load_world(write(R"(robot: robot.yaml
patient:
  spasticity:
    ankle: {threshold_deg_s: 30, gain_Nm_s_rad: 2, catch_torque_max_Nm: 4, release_s: 0.2}
  effort:
    knee:
      time_s: [0, 1, 1, 3]
      torque_Nm: [0, 0, 2, 2]
      phase: {period_s: 2, start_s: 0.5, phase_pct: [0, 50], torque_Nm: [1, -1]}
      assist_gain_Nm_s_rad: -0.5
      assist_torque_max_Nm: 3
)"));
  EXPECT_TRUE(w.patient.present);
  const SpasticityParams& s = w.patient.spasticity[2];
  EXPECT_TRUE(s.present);
  EXPECT_NEAR(s.threshold_rad_s, 30.0 * kDeg, 1e-15);
  EXPECT_EQ(s.stretch, StretchDirection::kBoth);
  const EffortScript& e = w.patient.effort[1];
  EXPECT_EQ(e.time.count, 4u);
  EXPECT_EQ(e.phase.count, 2u);
  EXPECT_DOUBLE_EQ(e.phase.x[1], 0.5);
  EXPECT_DOUBLE_EQ(e.period_s, 2.0);
  EXPECT_DOUBLE_EQ(e.phase_start_s, 0.5);
  EXPECT_DOUBLE_EQ(e.assist_gain_Nm_s_rad, -0.5);
  EXPECT_FALSE(w.patient.effort[0].scripted());
}

}  // namespace
}  // namespace llrr::sim
