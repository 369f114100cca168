// Bad exercises are refused with a message naming the file, the key or joint, the value and
// the limit, before anything can move (compile_exercise returns no player).
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <numbers>

#include "firmware/exercise/exercise.h"
#include "firmware/exercise/exercise_player.h"

namespace llrr::firmware {
namespace {

using ::testing::AllOf;
using ::testing::ContainsRegex;
using ::testing::HasSubstr;
constexpr double kDeg = std::numbers::pi / 180.0;
const Posture kSupine = Posture::supine();
const Vec3 kNeutral = Posture::supine().to_model_rad(Vec3::Zero());

std::string write_temp(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / "llrr_exercise_test";
  std::filesystem::create_directories(dir);
  const auto path = dir / name;
  std::ofstream(path) << text;
  return path.string();
}

std::string load_error(const std::string& name, const std::string& text) {
  try {
    load_exercise(write_temp(name, text));
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "<accepted>";
}

// Compiles and expects a refusal; returns its message (and that no player came back).
std::string refusal(const Exercise& ex, const ExerciseLimits& limits, const Vec3& start = kNeutral) {
  std::unique_ptr<ExercisePlayer> p;
  try {
    p = compile_exercise(ex, kSupine, limits, start);
  } catch (const ExerciseRefused& e) {
    EXPECT_EQ(p, nullptr);
    return e.what();
  }
  return "<accepted>";
}

const char* kCpm = R"(name: test
type: cpm
joint: knee
from_deg: 0
to_deg: 60
speed_deg_s: 30
)";

std::string cpm_with(const std::string& replace, const std::string& with) {
  std::string s = kCpm;
  s.replace(s.find(replace), replace.size(), with);
  return s;
}

TEST(ExerciseRefusal, OutsideTheRangeOfMotion) {
  const std::string file = write_temp("deep-knee.yaml", cpm_with("to_deg: 60", "to_deg: 125"));
  const std::string msg = refusal(load_exercise(file), default_exercise_limits(kSupine));
  EXPECT_THAT(msg, AllOf(HasSubstr("deep-knee.yaml"), HasSubstr("knee reaches 125.0° flexion"),
                         HasSubstr("model q2 = -2.182 rad"), HasSubstr("at t = 4.167 s"),
                         HasSubstr("position soft limit q2 in [-2.094, 0.035] rad"),
                         HasSubstr("knee flexion -2.0° to 120.0° in the supine posture"),
                         HasSubstr("during the exercise")));
}

TEST(ExerciseRefusal, TooFast) {
  ExerciseLimits limits = default_exercise_limits(kSupine);
  limits.joint[1].max_velocity_rad_s = 60.0 * kDeg;
  // 30 deg/s mean peaks at 56.25 deg/s: fits 60 deg/s. 40 deg/s mean peaks at 75: refused.
  EXPECT_NO_THROW(compile_exercise(load_exercise_string(kCpm, "ok.yaml"), kSupine, limits, kNeutral));
  const std::string msg =
      refusal(load_exercise_string(cpm_with("speed_deg_s: 30", "speed_deg_s: 40"), "fast.yaml"), limits);
  // Peak 1.875 x 40 = 75 deg/s at mid-sweep (60 deg / 40 deg/s = 1.5 s a sweep).
  EXPECT_THAT(msg, AllOf(HasSubstr("exercise 'test' (fast.yaml)"), HasSubstr("knee speed 75.0 °/s"),
                         HasSubstr("at t = 0.750 s"),
                         HasSubstr("exceeds the velocity limit 60.0 °/s (1.047 rad/s)"),
                         HasSubstr("CPM sweep peaks at 1.875 x speed_deg_s")));
}

TEST(ExerciseRefusal, AccelerationLimit) {
  ExerciseLimits limits = default_exercise_limits(kSupine);
  limits.joint[1].max_acceleration_rad_s2 = 50.0 * kDeg;  // 60 deg in 2 s peaks at 86.6 deg/s^2
  const std::string msg = refusal(load_exercise_string(kCpm, "acc.yaml"), limits);
  EXPECT_THAT(msg, AllOf(HasSubstr("knee acceleration"), HasSubstr("exceeds the acceleration cap 50 °/s²")));
}

TEST(ExerciseRefusal, SoftStartFromAPoseOutsideTheLimits) {
  const Vec3 start = kSupine.to_model_rad(Vec3(-20 * kDeg, 0, 0));  // hip below -10 deg
  const std::string msg = refusal(load_exercise_string(kCpm, "s.yaml"), default_exercise_limits(kSupine), start);
  EXPECT_THAT(msg, AllOf(HasSubstr("hip reaches -20.0° flexion"), HasSubstr("at the measured start pose")));
  const Vec3 nan_start(std::nan(""), 0.0, 1.5);
  EXPECT_THAT(refusal(load_exercise_string(kCpm, "s.yaml"), default_exercise_limits(kSupine), nan_start),
              HasSubstr("not finite"));
  // Also when the exercise itself would not depend on the measured pose (gait).
  EXPECT_THAT(refusal(load_exercise("gait"), default_exercise_limits(kSupine), nan_start), HasSubstr("not finite"));
}

TEST(ExerciseRefusal, SoftStartTooFast) {
  ExerciseLimits limits = default_exercise_limits(kSupine);
  limits.start_speed_rad_s = 150.0 * kDeg;  // peaks at 281 deg/s, beyond 200 deg/s
  limits.start_min_duration_s = 0.0;
  const Vec3 start = kSupine.to_model_rad(Vec3(0, 90 * kDeg, 0));
  EXPECT_THAT(refusal(load_exercise_string(kCpm, "s.yaml"), limits, start),
              AllOf(HasSubstr("knee speed"), HasSubstr("during the soft start from the measured pose")));
}

TEST(ExerciseRefusal, SoftStopThatWouldOvershootALimit) {
  // The plan ends 1 deg inside the knee limit; a very gentle brake would carry it beyond.
  ExerciseLimits limits = default_exercise_limits(kSupine);
  limits.joint[1].min_rad = -61.0 * kDeg;
  EXPECT_NO_THROW(compile_exercise(load_exercise_string(kCpm, "s.yaml"), kSupine, limits, kNeutral));
  limits.stop = {1.0, 1.0};
  EXPECT_THAT(refusal(load_exercise_string(kCpm, "s.yaml"), limits),
              AllOf(::testing::ContainsRegex("knee reaches (6[1-9]|[7-9][0-9])\\.[0-9]° flexion"),
                    HasSubstr("during a soft stop requested at t = "),
                    HasSubstr("position soft limit q2")));
}

TEST(ExerciseFile, UnknownJoint) {
  EXPECT_THAT(load_error("elbow.yaml", cpm_with("joint: knee", "joint: elbow")),
              AllOf(ContainsRegex("elbow\\.yaml:[0-9]+:[0-9]+: joint = elbow"), HasSubstr("allowed values: hip, knee, ankle")));
  EXPECT_THAT(load_error("pose.yaml", std::string(kCpm) + "hold_pose_deg: {hip: 0, wrist: 10}\n"),
              AllOf(ContainsRegex("pose\\.yaml:[0-9]+:[0-9]+: hold_pose_deg\\.wrist = 10"), HasSubstr("unknown joint 'wrist'"),
                    HasSubstr("allowed: hip, knee, ankle")));
  EXPECT_THAT(load_error("self.yaml", std::string(kCpm) + "hold_pose_deg: {knee: 10}\n"),
              HasSubstr("hold_pose_deg.knee = 10: the knee is the CPM joint"));
}

TEST(ExerciseFile, MalformedYamlGivesFileLineColumn) {
  const std::string msg = load_error("broken.yaml", "name: x\ntype: cpm\nfrom_deg: [0, 60\n");
  EXPECT_THAT(msg, AllOf(HasSubstr("broken.yaml:"), HasSubstr("malformed YAML")));
  EXPECT_THAT(msg, ::testing::ContainsRegex("broken\\.yaml:[0-9]+:[0-9]+: malformed YAML"));
  EXPECT_THAT(load_error("list.yaml", "- 1\n- 2\n"), HasSubstr("expected a map"));
}

TEST(ExerciseFile, MissingKeys) {
  EXPECT_THAT(load_error("nospeed.yaml", cpm_with("speed_deg_s: 30\n", "")),
              AllOf(ContainsRegex("nospeed\\.yaml:[0-9]+:[0-9]+: speed_deg_s = <missing>"), HasSubstr("allowed [0.1, 360] deg/s")));
  EXPECT_THAT(load_error("notype.yaml", "name: x\n"), ContainsRegex("notype\\.yaml:[0-9]+:[0-9]+: type = <missing>"));
  EXPECT_THAT(load_error("nojoint.yaml", cpm_with("joint: knee\n", "")),
              AllOf(HasSubstr("joint = <missing>"), HasSubstr("hip, knee, ankle")));
  EXPECT_THAT(load_error("nocurve.yaml", "type: gait\nperiod_s: 2\ncurves:\n  hip: {phase_pct: [0, 30, 60], "
                                         "angle_deg: [0, 10, 0]}\n"),
              ContainsRegex("nocurve\\.yaml:[0-9]+:[0-9]+: curves\\.knee = <missing>"));
}

TEST(ExerciseFile, WrongTypesAndValues) {
  EXPECT_THAT(load_error("t1.yaml", cpm_with("speed_deg_s: 30", "speed_deg_s: fast")),
              ContainsRegex("t1\\.yaml:[0-9]+:[0-9]+: speed_deg_s = fast: expected a number"));
  EXPECT_THAT(load_error("t2.yaml", cpm_with("speed_deg_s: 30", "speed_deg_s: 0")),
              HasSubstr("speed_deg_s = 0: out of range, allowed [0.1, 360] deg/s"));
  EXPECT_THAT(load_error("t3.yaml", std::string(kCpm) + "repetitions: 2.5\n"),
              HasSubstr("repetitions = 2.5: expected an integer"));
  EXPECT_THAT(load_error("t4.yaml", cpm_with("type: cpm", "type: yoga")),
              HasSubstr("type = yoga: allowed values: cpm, gait"));
  EXPECT_THAT(load_error("t5.yaml", std::string(kCpm) + "sped: 3\n"), ContainsRegex("t5\\.yaml:[0-9]+:[0-9]+: sped: unknown key"));
  EXPECT_THAT(load_error("t6.yaml", cpm_with("to_deg: 60", "to_deg: 0")), HasSubstr("to_deg = 0: equals from_deg"));
  EXPECT_THAT(load_error("t7.yaml", "type: gait\nperiod_s: 2\ncurves:\n"
                                    "  hip: {phase_pct: [0, 50, 40], angle_deg: [0, 10, 0]}\n"),
              HasSubstr("curves.hip.phase_pct[2] = 40: phases must increase strictly"));
  EXPECT_THAT(load_error("t8.yaml", "type: gait\nperiod_s: 2\ncurves:\n"
                                    "  hip: {phase_pct: [0, 50, 70, 90], angle_deg: [0, 10, 5]}\n"),
              HasSubstr("curves.hip.angle_deg = <3 values>: needs one angle per phase_pct entry (4)"));
  EXPECT_THAT(load_error("t9.yaml", "type: gait\nperiod_s: 2\ncurves:\n  elbow: {}\n"),
              HasSubstr("curves.elbow = <elbow>: unknown joint 'elbow'"));
}

TEST(ExerciseFile, UnknownNameOrMissingFile) {
  try {
    load_exercise("cpm-elbow");
    FAIL() << "accepted";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), AllOf(HasSubstr("'cpm-elbow'"), HasSubstr("cpm-knee, cpm-hip, cpm-ankle, gait")));
  }
}

}  // namespace
}  // namespace llrr::firmware
