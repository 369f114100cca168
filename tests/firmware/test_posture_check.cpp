// The board loader's posture consistency check (firmware/README.md, "Posture consistency"):
// the shipped boards load; a board edited to put the posture's neutral outside the soft limits,
// to reach beyond the normal human range of motion, to cut the relaxed foot's passive hang off
// with its ankle hard limit, or to end sessions outside the soft limits is refused naming the
// file, the key, the value and the reason. The expected anatomical figures are worked out here
// from the posture maps of firmware/exercise/README.md, not taken from the code.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "firmware/config/board_config.h"
#include "firmware/config/patient_profile.h"
#include "firmware/config/rest_pose.h"
#include "sim/yaml/config_reader.h"
#include "tests/support/board_load_error.h"
#include "tests/support/board_text.h"

namespace llrr::firmware {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const std::string kSrc = LLRR_SOURCE_DIR;

using test::edited;

// Loads `text` from a file; returns the error ("" when it loads).
std::string load_error(const std::string& text, const std::string& name) {
  return test::board_load_error(text, "llrr_posture_" + name);
}
using test::read_all;

// A shipped board with its robot and world named by absolute path, so the copy loads anywhere.
std::string board_text(const std::string& name) { return test::sim_board_text(name); }

TEST(PostureCheck, ShippedBoardsLoad) {
  for (const char* b : {"/boards/sim/board.yaml", "/boards/sim/supine.yaml", "/boards/sim/seated.yaml",
                        "/boards/vcan-bench/board.yaml", "/boards/llrr-controller/board.yaml",
                        "/tests/closed_loop/homing/board.yaml"}) {
    EXPECT_NO_THROW((void)load_board_config(kSrc + b)) << b;
  }
  EXPECT_EQ(load_board_config(kSrc + "/boards/sim/seated.yaml").posture, "seated");
}

// Standing: hip q1 = flexion - 90, so the neutral (the hanging leg) is q1 = -90.
TEST(PostureCheck, TheNeutralOutsideTheSoftLimitsIsRefused) {
  const std::string e = load_error(
      edited(board_text("board.yaml"), "hip:   {soft_min_deg: -100, soft_max_deg: 0,   hard_min_deg: -105",
             "hip:   {soft_min_deg: -80,  soft_max_deg: 0,   hard_min_deg: -85"),
      "neutral");
  EXPECT_THAT(e, AllOf(HasSubstr("llrr_posture_neutral.yaml"), HasSubstr("limits.hip.soft_min_deg = -80"),
                       HasSubstr("standing posture's neutral (model angle -90 deg) lies outside the soft limits")));
  // Seated: the neutral is hip and knee flexed 90 (q = 0, -90, 90); a hip soft maximum below 0 misses it.
  const std::string s = load_error(edited(board_text("seated.yaml"), "soft_max_deg: 5,   hard_min_deg: -58",
                                          "soft_max_deg: -5,  hard_min_deg: -58"),
                                   "neutral_seated");
  EXPECT_THAT(s, AllOf(HasSubstr("limits.hip.soft_max_deg = -5"), HasSubstr("seated posture's neutral (model angle 0 deg)")));
}

TEST(PostureCheck, SoftLimitsBeyondTheHumanRangeOfMotionAreRefused) {
  // Ankle q3 = 90 + dorsiflexion: 120 is 30 deg of dorsiflexion, beyond the table's widest 20.
  const std::string df = load_error(
      edited(board_text("board.yaml"), "soft_max_deg: 110, hard_min_deg: 35", "soft_max_deg: 120, hard_min_deg: 35"),
      "dorsiflexion");
  EXPECT_THAT(df, AllOf(HasSubstr("llrr_posture_dorsiflexion.yaml"), HasSubstr("limits.ankle.soft_max_deg = 120"),
                        HasSubstr("30 deg of ankle dorsiflexion (standing), beyond 20 deg")));
  // Knee q2 = -flexion: a soft minimum of -150 is 150 deg of flexion, beyond the widest 141.9.
  const std::string kf = load_error(edited(board_text("board.yaml"), "knee:  {soft_min_deg: -120, soft_max_deg: 2,   hard_min_deg: -125",
                                           "knee:  {soft_min_deg: -150, soft_max_deg: 2,   hard_min_deg: -155"),
                                    "knee_flexion");
  EXPECT_THAT(kf, AllOf(HasSubstr("limits.knee.soft_min_deg = -150"), HasSubstr("150 deg of knee flexion (standing), beyond 141.9 deg")));
  // Hip q1 = flexion - 90: a soft minimum of -125 is 35 deg of extension, beyond the widest 30.
  const std::string he = load_error(edited(board_text("board.yaml"), "hip:   {soft_min_deg: -100, soft_max_deg: 0,   hard_min_deg: -105",
                                           "hip:   {soft_min_deg: -125, soft_max_deg: 0,   hard_min_deg: -130"),
                                    "hip_extension");
  EXPECT_THAT(he, AllOf(HasSubstr("limits.hip.soft_min_deg = -125"), HasSubstr("35 deg of hip extension (standing), beyond 30 deg")));
  // At the table's value itself it loads (dorsiflexion 20 = q3 110 is the shipped board's).
  EXPECT_EQ(load_error(board_text("board.yaml"), "shipped"), "");
}

// The board's old ankle limits (hard 55 = plantarflexion 35): the relaxed foot hangs to about
// plantarflexion 55, past that hard limit.
TEST(PostureCheck, AnAnkleHardLimitInsideTheFootsPassiveHangIsRefused) {
  const std::string e = load_error(edited(board_text("board.yaml"), "ankle: {soft_min_deg: 40,   soft_max_deg: 110, hard_min_deg: 35,",
                                          "ankle: {soft_min_deg: 60,   soft_max_deg: 110, hard_min_deg: 55,"),
                                   "hang");
  EXPECT_THAT(e, AllOf(HasSubstr("llrr_posture_hang.yaml"), HasSubstr("limits.ankle.hard_min_deg = 55"),
                       HasSubstr("does not contain the relaxed foot's passive hang (model angle 35.4 deg")));
  // The same limits on a commissioning board (the robot alone: no foot to hang) load.
  std::string robot_alone = edited(board_text("board.yaml"), "ankle: {soft_min_deg: 40,   soft_max_deg: 110, hard_min_deg: 35,",
                                   "ankle: {soft_min_deg: 60,   soft_max_deg: 120, hard_min_deg: 55,");
  robot_alone = edited(robot_alone, "commissioning: false", "commissioning: true");
  robot_alone = edited(robot_alone, "rest_pose_deg: [-90, -3, 42]", "rest_pose_deg: [-90, -3, 62]");
  EXPECT_EQ(load_error(robot_alone, "robot_alone"), "");
}

TEST(PostureCheck, ARestPoseOutsideTheSoftLimitsIsRefused) {
  const std::string e = load_error(
      edited(board_text("board.yaml"), "rest_pose_deg: [-90, -3, 42]", "rest_pose_deg: [-90, -3, 30]"), "rest");
  EXPECT_THAT(e, AllOf(HasSubstr("llrr_posture_rest.yaml"), HasSubstr("session_end.rest_pose_deg = [-90, -3, 30]"),
                       HasSubstr("the ankle's rest angle 30 deg lies outside its soft limits [40, 110] deg")));
  const std::string speed = load_error(
      edited(board_text("board.yaml"), "speed_deg_s: 10 ", "speed_deg_s: 300 "), "rest_speed");
  EXPECT_THAT(speed, HasSubstr("session_end.speed_deg_s = 300"));
}

// The patient's range tightens the soft limits: a rest pose inside the board's but outside the
// patient's is refused at the session, naming where it came from.
TEST(PostureCheck, TheRestPoseIsCheckedAgainstThePatientsRange) {
  BoardConfig board = load_board_config(kSrc + "/boards/sim/board.yaml");
  PatientProfile p = reference_patient_profile();
  p.rom_rad[2].min_rad = -30.0 * 3.14159265358979323846 / 180.0;  // plantarflexion 30: soft min 60
  ASSERT_FALSE(apply_patient_limits(p, board).has_value());
  Vec3 rest;
  const auto why = resolve_rest_pose(board, &p, controller_model(board, &p), rest);
  ASSERT_TRUE(why.has_value());
  EXPECT_THAT(*why, AllOf(HasSubstr("session_end.rest_pose_deg"), HasSubstr("the ankle at model angle 42 deg lies outside its soft limits [60, 110]")));
  // The profile's own rest pose (anatomical) overrides the board's.
  p.rest_pose_anatomical_rad[static_cast<std::size_t>(2)] = std::array<double, 3>{0.0, 0.05, -0.45};
  ASSERT_FALSE(resolve_rest_pose(board, &p, controller_model(board, &p), rest).has_value());
  EXPECT_NEAR(rest[0], -1.5707963, 1e-6);
  EXPECT_NEAR(rest[1], -0.05, 1e-12);
  EXPECT_NEAR(rest[2], 1.5707963 - 0.45, 1e-6);
}

// Reachable: the supine board's default rest (the leg straight) needs more hip torque than its cap.
TEST(PostureCheck, ARestPoseTheDrivesCannotHoldIsRefused) {
  const BoardConfig board = load_board_config(kSrc + "/boards/sim/supine.yaml");
  Vec3 rest;
  const auto why = resolve_rest_pose(board, nullptr, board.robot, rest);
  ASSERT_TRUE(why.has_value());
  // The straight robot leg lying horizontal, the foot upright: 9.81 x (3.2 x 0.2 + 3.1 x (0.4 + 0.24) +
  // 0.25 x 0.88) = 27.9 N m at the hip.
  EXPECT_THAT(*why, AllOf(HasSubstr("the hip would have to hold 27.9 N m"), HasSubstr("beyond its 27.4 N m")));
}

}  // namespace
}  // namespace llrr::firmware
