// The patient profile: loading (good files and the errors of bad ones), the limits it
// tightens and the ones it refuses, and the leg it puts into the controller's model.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <string>

#include "firmware/config/board_config.h"
#include "firmware/config/patient_profile.h"
#include "firmware/exercise/posture.h"
#include "firmware/safety/supervisor.h"
#include "sim/dynamics/rigid_model.h"
#include "sim/yaml/config_reader.h"

namespace llrr::firmware {
namespace {

const std::string kSrc = LLRR_SOURCE_DIR;
const std::string kBoard = kSrc + "/boards/sim/board.yaml";
const std::string kSupine = kSrc + "/boards/sim/supine.yaml";
constexpr double kDeg = std::numbers::pi / 180.0;

std::string write_profile(const std::string& name, const std::string& text) {
  const auto p = std::filesystem::path(::testing::TempDir()) / ("llrr_patient_" + name + ".yaml");
  std::ofstream(p) << text;
  return p.string();
}

const char* kGood =
    "name: test\n"
    "height_m: 1.80\n"
    "mass_kg: 80\n"
    "sex: female\n"
    "side: left\n"
    "hip:   {rom_deg: {min: -5, max: 80}, velocity_max_deg_s: 100}\n"
    "knee:  {rom_deg: {min: 0, max: 100}, velocity_max_deg_s: 60}\n"
    "ankle: {rom_deg: {min: -20, max: 15}, velocity_max_deg_s: 90}\n";

std::string error_of(const std::string& text) {
  const std::string path = write_profile("bad", text);
  try {
    (void)load_patient_profile(path);
  } catch (const sim::yaml::ConfigError& e) {
    return e.what();
  }
  return "<accepted>";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const auto at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return s.replace(at, from.size(), to);
}

TEST(PatientProfile, LoadsItsValuesInSI) {
  const PatientProfile p = load_patient_profile(write_profile("good", kGood));
  EXPECT_EQ(p.name, "test");
  EXPECT_DOUBLE_EQ(p.height_m, 1.80);
  EXPECT_DOUBLE_EQ(p.mass_kg, 80.0);
  EXPECT_EQ(p.sex, sim::Sex::kFemale);
  EXPECT_EQ(p.side, "left");
  EXPECT_NEAR(p.rom_rad[0].min_rad, -5.0 * kDeg, 1e-12);
  EXPECT_NEAR(p.rom_rad[1].max_rad, 100.0 * kDeg, 1e-12);
  EXPECT_NEAR(p.velocity_max_rad_s[1], 60.0 * kDeg, 1e-12);
}

TEST(PatientProfile, EveryShippedProfileLoadsAndFitsEveryShippedBoard) {
  for (const char* name : {"reference", "small-female", "tall-male", "narrow-knee"}) {
    const PatientProfile p = load_patient_profile(kSrc + "/boards/patients/" + name + ".yaml");
    for (const char* b : {"sim/board.yaml", "sim/supine.yaml", "vcan-bench/board.yaml", "llrr-controller/board.yaml"}) {
      BoardConfig board = load_board_config(kSrc + "/boards/" + b);
      EXPECT_EQ(apply_patient_limits(p, board), std::nullopt) << name << " on " << b;
    }
  }
}

// The default profile is built in: the same text as the shipped file, loaded the same way.
TEST(PatientProfile, TheBuiltInReferenceIsTheShippedFile) {
  std::ifstream in(kSrc + "/boards/patients/reference.yaml");
  const std::string file((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(std::string(reference_patient_yaml()), file) << "edit firmware/config/patient_profile.cpp with the file";
  const PatientProfile a = reference_patient_profile();
  const PatientProfile b = load_patient_profile(kSrc + "/boards/patients/reference.yaml");
  EXPECT_EQ(a.file, kReferencePatientFile);
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.height_m, b.height_m);
  EXPECT_EQ(a.mass_kg, b.mass_kg);
  EXPECT_EQ(a.sex, b.sex);
  EXPECT_EQ(a.side, b.side);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_EQ(a.rom_rad[j].min_rad, b.rom_rad[j].min_rad);
    EXPECT_EQ(a.rom_rad[j].max_rad, b.rom_rad[j].max_rad);
    EXPECT_EQ(a.velocity_max_rad_s[j], b.velocity_max_rad_s[j]);
  }
}

TEST(PatientProfile, BadFilesAreRefusedNamingFileLineKeyValueAndRange) {
  EXPECT_NE(error_of(replaced(kGood, "max: 80}", "max: 150}")).find(":6:33: hip.rom_deg.max = 150"), std::string::npos)
      << error_of(replaced(kGood, "max: 80}", "max: 150}"));
  EXPECT_NE(error_of(replaced(kGood, "max: 80}", "max: 150}")).find("[-30, 135]"), std::string::npos);
  EXPECT_NE(error_of(replaced(kGood, "height_m: 1.80", "height_m: 3")).find(":2:11: height_m = 3"), std::string::npos)
      << error_of(replaced(kGood, "height_m: 1.80", "height_m: 3"));
  EXPECT_NE(error_of(replaced(kGood, "sex: female", "sex: other")).find("sex = other"), std::string::npos);
  EXPECT_NE(error_of(replaced(kGood, "sex: female\n", "")).find("sex"), std::string::npos);
  EXPECT_NE(error_of(replaced(kGood, "min: 0, max: 100", "min: 60, max: 50")).find("knee.rom_deg.max = 50"),
            std::string::npos)
      << error_of(replaced(kGood, "min: 0, max: 100", "min: 60, max: 50"));
  EXPECT_NE(error_of(replaced(kGood, "velocity_max_deg_s: 60", "velocity_max_deg_s: 500")).find("knee.velocity_max_deg_s = 500"),
            std::string::npos);
  EXPECT_NE(error_of(replaced(kGood, "side: left", "side: left\nweight_kg: 3")).find("weight_kg"), std::string::npos);
  EXPECT_NE(error_of(replaced(kGood, "ankle: {rom_deg: {min: -20, max: 15}, velocity_max_deg_s: 90}\n", "")).find("ankle"),
            std::string::npos);
}

TEST(PatientProfile, RangeOfMotionTightensTheSoftLimitsAndSpeedCapsTheVelocity) {
  BoardConfig board = load_board_config(kBoard);
  const BoardConfig before = board;
  const PatientProfile p = load_patient_profile(kSrc + "/boards/patients/narrow-knee.yaml");
  ASSERT_EQ(apply_patient_limits(p, board), std::nullopt);
  // Knee flexion 10..50 deg is model angle -50..-10 deg (q2 = -knee flexion).
  EXPECT_NEAR(board.limits.joints[1].soft_min_rad, -50.0 * kDeg, 1e-12);
  EXPECT_NEAR(board.limits.joints[1].soft_max_rad, -10.0 * kDeg, 1e-12);
  EXPECT_NEAR(board.limits.joints[1].velocity_max_rad_s, 40.0 * kDeg, 1e-12);
  // Hip -10..90 and ankle -30..20 (model -100..0, 60..110): the hip's equal the board's, the
  // ankle's maximum tightens from 120 to 110; the hard limits never move.
  EXPECT_NEAR(board.limits.joints[0].soft_min_rad, before.limits.joints[0].soft_min_rad, 1e-12);
  EXPECT_NEAR(board.limits.joints[0].soft_max_rad, before.limits.joints[0].soft_max_rad, 1e-12);
  EXPECT_NEAR(board.limits.joints[2].soft_max_rad, 110.0 * kDeg, 1e-12);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_EQ(board.limits.joints[j].hard_min_rad, before.limits.joints[j].hard_min_rad);
    EXPECT_EQ(board.limits.joints[j].hard_max_rad, before.limits.joints[j].hard_max_rad);
  }
}

TEST(PatientProfile, NeverWidensTheBoardsLimits) {
  BoardConfig board = load_board_config(kBoard);
  const BoardConfig before = board;
  // A range wider than the soft limits (still inside the hard ones) and caps above the board's.
  PatientProfile p = load_patient_profile(kSrc + "/boards/patients/reference.yaml");
  p.rom_rad[1] = {-6.0 * kDeg, 124.0 * kDeg};
  p.velocity_max_rad_s = {250.0 * kDeg, 250.0 * kDeg, 250.0 * kDeg};
  board.limits.joints[0].velocity_max_rad_s = 100.0 * kDeg;
  ASSERT_EQ(apply_patient_limits(p, board), std::nullopt);
  EXPECT_EQ(board.limits.joints[1].soft_min_rad, before.limits.joints[1].soft_min_rad);
  EXPECT_EQ(board.limits.joints[1].soft_max_rad, before.limits.joints[1].soft_max_rad);
  EXPECT_NEAR(board.limits.joints[0].velocity_max_rad_s, 100.0 * kDeg, 1e-12);
}

// tracking_corridor_deg (the tracking limit at 0 % guidance) lowers the board's, never raises
// it; out of its range it is refused naming the key, value and range.
TEST(PatientProfile, TrackingCorridorLowersTheBoardsNeverRaisesIt) {
  const std::string text = replaced(replaced(kGood, "velocity_max_deg_s: 60}", "velocity_max_deg_s: 60, tracking_corridor_deg: 12}"),
                                    "velocity_max_deg_s: 100}", "velocity_max_deg_s: 100, tracking_corridor_deg: 35}");
  const PatientProfile p = load_patient_profile(write_profile("corridor", text));
  EXPECT_NEAR(p.tracking_corridor_rad[1], 12.0 * kDeg, 1e-12);
  EXPECT_EQ(p.tracking_corridor_rad[2], OutputCaps::kNone);
  BoardConfig board = load_board_config(kBoard);
  ASSERT_NEAR(board.limits.joints[0].tracking_corridor_rad, 30.0 * kDeg, 1e-12);  // boards/sim/board.yaml
  ASSERT_EQ(apply_patient_limits(p, board), std::nullopt);
  EXPECT_NEAR(board.limits.joints[0].tracking_corridor_rad, 30.0 * kDeg, 1e-12) << "35 does not raise the board's 30";
  EXPECT_NEAR(board.limits.joints[1].tracking_corridor_rad, 12.0 * kDeg, 1e-12);
  EXPECT_NEAR(board.limits.joints[2].tracking_corridor_rad, 30.0 * kDeg, 1e-12);
  EXPECT_NEAR(tracking_limit_rad(board.limits.joints[1], 0.0), 12.0 * kDeg, 1e-12);
  const std::string bad = error_of(replaced(kGood, "velocity_max_deg_s: 60}", "velocity_max_deg_s: 60, tracking_corridor_deg: 41}"));
  EXPECT_NE(bad.find("knee.tracking_corridor_deg = 41"), std::string::npos) << bad;
  EXPECT_NE(bad.find("[0.1, 40]"), std::string::npos) << bad;
}

TEST(PatientProfile, RangeOutsideTheHardLimitsIsRefusedNamingTheJointAndValue) {
  BoardConfig board = load_board_config(kBoard);
  const BoardConfig before = board;
  PatientProfile p = load_patient_profile(kSrc + "/boards/patients/reference.yaml");
  p.rom_rad[0].max_rad = 120.0 * kDeg;  // standing: model 30 deg, hard max 5 deg
  const auto why = apply_patient_limits(p, board);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("hip.rom_deg.max = 120 deg (model angle 30 deg, standing) lies outside the hard limits [-105, 5] deg"),
            std::string::npos)
      << *why;
  // The knee's flexion maps to the model's minimum: the message still names the file's key.
  p = load_patient_profile(kSrc + "/boards/patients/reference.yaml");
  p.rom_rad[1].max_rad = 130.0 * kDeg;
  const auto knee = apply_patient_limits(p, board);
  ASSERT_TRUE(knee.has_value());
  EXPECT_NE(knee->find("knee.rom_deg.max = 130 deg (model angle -130 deg"), std::string::npos) << *knee;
  for (std::size_t j = 0; j < 3; ++j) EXPECT_EQ(board.limits.joints[j].soft_max_rad, before.limits.joints[j].soft_max_rad);
}

// The controller's model: the board's robot with the profile's leg. Its gravity torque must be
// what the robot's links plus a leg from de Leva's table give, computed here on its own:
// per link, mass and first moment (mass x COM distance) add; G_i = g sum_{k>=i} d y_k / d q_i.
TEST(PatientProfile, ControllerModelCarriesTheProfilesLeg) {
  const BoardConfig board = load_board_config(kBoard);
  PatientProfile p = load_patient_profile(kSrc + "/boards/patients/tall-male.yaml");
  BoardConfig attached = board;
  attached.commissioning = false;
  const sim::RobotParams model = controller_model(attached, &p);
  // de Leva 1996, Table 4, male (REFERENCES.md section 1): mass fraction, length / stature
  // (mm / 1741 mm), COM fraction from the proximal end.
  const double frac_m[] = {0.1416, 0.0433, 0.0137};
  const double frac_l[] = {422.2 / 1741.0, 434.0 / 1741.0, 258.1 / 1741.0};
  const double frac_c[] = {0.4095, 0.4459, 0.4415};
  const double g = 9.81;
  double m[3], moment[3], len[3];
  for (int k = 0; k < 3; ++k) {
    const double leg_m = frac_m[k] * p.mass_kg;
    const double leg_com = frac_c[k] * frac_l[k] * p.height_m;
    m[k] = board.robot.links[static_cast<std::size_t>(k)].mass_kg + leg_m;
    moment[k] = board.robot.links[static_cast<std::size_t>(k)].mass_kg * board.robot.links[static_cast<std::size_t>(k)].com_m +
                leg_m * leg_com;
    len[k] = board.robot.links[static_cast<std::size_t>(k)].length_m;
  }
  const sim::RigidModel rigid(model);
  for (const Vec3& q : {Vec3(-60 * kDeg, -30 * kDeg, 80 * kDeg), Vec3(-90 * kDeg, 0.0, 90 * kDeg), Vec3(0.2, -1.0, 1.9)}) {
    const double th[] = {q[0], q[0] + q[1], q[0] + q[1] + q[2]};
    sim::RigidTerms t;
    rigid.compute(q, Vec3::Zero(), t);
    for (int i = 0; i < 3; ++i) {
      double gi = 0.0;
      for (int k = i; k < 3; ++k) {
        gi += moment[k] * std::cos(th[k]);
        for (int n = i; n < k; ++n) gi += m[k] * len[n] * std::cos(th[n]);
      }
      EXPECT_NEAR(t.G[i], g * gi, 1e-9 * (1.0 + std::fabs(g * gi))) << "joint " << i;
    }
  }
  // The leg is really there: the hip's holding torque at 30 deg of flexion grows by the leg.
  sim::RigidTerms robot_only, with_leg;
  sim::RigidModel(board.robot).compute(Vec3(-60 * kDeg, 0.0, 90 * kDeg), Vec3::Zero(), robot_only);
  rigid.compute(Vec3(-60 * kDeg, 0.0, 90 * kDeg), Vec3::Zero(), with_leg);
  EXPECT_GT(std::fabs(with_leg.G[0]), 2.0 * std::fabs(robot_only.G[0]));
  // A commissioning board (no patient) keeps the robot alone.
  BoardConfig commissioning = board;
  commissioning.commissioning = true;
  EXPECT_EQ(controller_model(commissioning, &p).links[0].mass_kg, board.robot.links[0].mass_kg);
}

}  // namespace
}  // namespace llrr::firmware
