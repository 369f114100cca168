// The caps before a session: an exercise whose plan needs more acceleration or torque than a
// joint's cap is refused naming exercise, joint, value, cap and time (validation, drive
// feasibility); the patient profile lowers the board's caps and never raises them.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "firmware/config/board_config.h"
#include "firmware/config/patient_profile.h"
#include "firmware/exercise/exercise.h"
#include "firmware/exercise/exercise_limits.h"
#include "firmware/exercise/exercise_player.h"
#include "firmware/exercise/feasibility.h"
#include "firmware/exercise/validation.h"
#include "sim/yaml/config_reader.h"

namespace llrr::firmware {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::StartsWith;

constexpr double kDeg = std::numbers::pi / 180.0;
const std::string kBoard = std::string(LLRR_SOURCE_DIR) + "/boards/sim/board.yaml";

std::unique_ptr<ExercisePlayer> cpm_knee(const BoardConfig& b, const ExerciseLimits& limits) {
  const Posture posture = *Posture::from_name(b.posture);
  return make_exercise_player(load_exercise("cpm-knee"), posture, limits, posture.to_model_rad(Vec3::Zero()));
}

ExerciseLimits limits_of(const BoardConfig& b) {
  ExerciseLimits l = default_exercise_limits(*Posture::from_name(b.posture));
  for (std::size_t j = 0; j < 3; ++j) {
    l.joint[j].min_rad = b.limits.joints[j].soft_min_rad;
    l.joint[j].max_rad = b.limits.joints[j].soft_max_rad;
    l.joint[j].max_velocity_rad_s = 0.8 * b.limits.joints[j].velocity_max_rad_s;
    l.joint[j].max_acceleration_rad_s2 = b.controller.caps.acceleration_max_rad_s2[j];
  }
  return l;
}

// cpm-knee sweeps 60 deg in 2 s along a minimum-jerk path, whose peak acceleration is
// 10 / sqrt(3) D / T^2 = 5.7735 x 60 / 4 = 86.6 deg/s^2, at T (1/2 - sqrt(3)/6) = 0.423 s into the
// stroke: a 50 deg/s^2 cap refuses it there.
TEST(CapRefusals, AnAccelerationBeyondTheCapIsRefusedNamingItsValueAndTime) {
  BoardConfig b = load_board_config(kBoard);
  ASSERT_DOUBLE_EQ(b.controller.caps.acceleration_max_rad_s2[1], 1500.0 * kDeg);
  EXPECT_EQ(validate(*cpm_knee(b, limits_of(b)), limits_of(b)), std::nullopt);
  b.controller.caps.acceleration_max_rad_s2[1] = 50.0 * kDeg;
  const auto why = validate(*cpm_knee(b, limits_of(b)), limits_of(b));
  ASSERT_TRUE(why.has_value());
  EXPECT_THAT(*why, AllOf(StartsWith("exercise 'cpm-knee' (built-in"), HasSubstr("knee acceleration 87 °/s²"),
                          HasSubstr("at t = 0.423 s during the exercise"), HasSubstr("exceeds the acceleration cap 50 °/s²"),
                          HasSubstr("limits.knee.acceleration_max_deg_s2")));
}

// The torque the plan needs, reported at its worst point: a cap just above it passes, just
// below it refuses, and the message names exercise, joint, value, cap and time.
TEST(CapRefusals, ATorqueBeyondTheCapIsRefusedAtItsWorstPoint) {
  const BoardConfig b = load_board_config(kBoard);
  const auto player = cpm_knee(b, limits_of(b));
  DriveFeasibilityLimits l;
  for (std::size_t j = 0; j < 3; ++j) l.current_max_A[j] = b.limits.joints[j].current_max_A;
  l.torque_max_Nm = b.controller.caps.torque_max_Nm;
  EXPECT_EQ(check_drive_feasibility(*player, b.robot, l, b.posture), std::nullopt);
  l.torque_max_Nm[1] = 2.0;
  const auto why = check_drive_feasibility(*player, b.robot, l, b.posture);
  ASSERT_TRUE(why.has_value());
  EXPECT_THAT(*why, AllOf(StartsWith("exercise 'cpm-knee' is beyond the knee drive in the standing posture: it needs "),
                          HasSubstr(" N m, above its torque cap of 2 N m (limits.knee.torque_max_Nm"),
                          HasSubstr(" at t = "), HasSubstr("during the exercise")));
  const auto at = why->find("it needs ") + 9;
  const double need = std::strtod(why->c_str() + at, nullptr);
  EXPECT_GT(need, 2.0);
  l.torque_max_Nm[1] = need + 0.01;
  EXPECT_EQ(check_drive_feasibility(*player, b.robot, l, b.posture), std::nullopt) << need;
  l.torque_max_Nm[1] = need - 0.01;
  EXPECT_NE(check_drive_feasibility(*player, b.robot, l, b.posture), std::nullopt) << need;
}

PatientProfile profile_with(const std::string& knee_extra, const std::string& ankle_extra) {
  const std::string text = std::string("height_m: 1.75\nmass_kg: 75\nsex: male\nside: right\n") +
                           "hip:   {rom_deg: {min: -10, max: 90},  velocity_max_deg_s: 250}\n" +
                           "knee:  {rom_deg: {min: -2,  max: 120}, velocity_max_deg_s: 250" + knee_extra + "}\n" +
                           "ankle: {rom_deg: {min: -30, max: 20},  velocity_max_deg_s: 250" + ankle_extra + "}\n";
  const auto p = std::filesystem::path(::testing::TempDir()) / "llrr_caps_profile.yaml";
  std::ofstream(p) << text;
  return load_patient_profile(p.string());
}

TEST(CapRefusals, ThePatientProfileLowersTheCapsAndNeverRaisesThem) {
  BoardConfig b = load_board_config(kBoard);
  const OutputCaps board_caps = b.controller.caps;
  const PatientProfile p = profile_with(", torque_max_Nm: 10, acceleration_max_deg_s2: 300",
                                        ", torque_max_Nm: 50, acceleration_max_deg_s2: 90000");
  ASSERT_EQ(apply_patient_limits(p, b), std::nullopt);
  EXPECT_DOUBLE_EQ(b.controller.caps.torque_max_Nm[1], 10.0);                 // lowered
  EXPECT_DOUBLE_EQ(b.controller.caps.acceleration_max_rad_s2[1], 300.0 * kDeg);
  EXPECT_DOUBLE_EQ(b.controller.caps.torque_max_Nm[2], board_caps.torque_max_Nm[2]);  // 50 > 14.4: kept
  EXPECT_DOUBLE_EQ(b.controller.caps.acceleration_max_rad_s2[2], board_caps.acceleration_max_rad_s2[2]);
  EXPECT_DOUBLE_EQ(b.controller.caps.torque_max_Nm[0], board_caps.torque_max_Nm[0]);  // none given
  // Out of range is refused naming the key.
  try {
    (void)profile_with(", torque_max_Nm: 0", "");
    FAIL() << "a zero torque cap was accepted";
  } catch (const sim::yaml::ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("knee.torque_max_Nm = 0"));
  }
}

}  // namespace
}  // namespace llrr::firmware
