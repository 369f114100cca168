// Built-in exercises: the embedded text is the file in firmware/exercise/builtin/, each loads,
// and each fits the default limits of its posture. Prints the peak speeds the board needs.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <numbers>
#include <sstream>

#include "firmware/exercise/builtin_exercises.h"
#include "firmware/exercise/exercise.h"
#include "firmware/exercise/exercise_player.h"

namespace llrr::firmware {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

TEST(BuiltinExercises, EmbeddedTextMatchesTheFiles) {
  ASSERT_EQ(builtin_exercises().size(), 4u);
  for (const BuiltinExercise& b : builtin_exercises()) {
    std::ifstream f(std::string(LLRR_SOURCE_DIR) + "/" + b.file, std::ios::binary);
    ASSERT_TRUE(f) << b.file;
    std::stringstream s;
    s << f.rdbuf();
    EXPECT_EQ(s.str(), b.yaml) << b.file << " differs from builtin_exercises.cpp: copy it there";
    EXPECT_EQ(load_exercise(b.name).name, b.name);
    // Loading the file by path gives the same exercise as by name.
    EXPECT_EQ(load_exercise(std::string(LLRR_SOURCE_DIR) + "/" + b.file).name, b.name);
  }
  EXPECT_NE(find_builtin_exercise("gait"), nullptr);
  EXPECT_EQ(find_builtin_exercise("nope"), nullptr);
}

TEST(BuiltinExercises, FitTheDefaultSupineLimitsAndReportTheirPeaks) {
  const Posture posture = Posture::supine();
  const ExerciseLimits limits = default_exercise_limits(posture);
  for (const BuiltinExercise& b : builtin_exercises()) {
    const Exercise ex = load_exercise(b.name);
    std::unique_ptr<ExercisePlayer> p;
    ASSERT_NO_THROW(p = compile_exercise(ex, posture, limits, posture.to_model_rad(Vec3::Zero()))) << b.name;
    Vec3 vmax = Vec3::Zero(), amax = Vec3::Zero(), qmin = Vec3::Constant(1e9), qmax = Vec3::Constant(-1e9);
    for (double t = 0.0; t <= p->duration_s(); t += 1e-3) {
      const Sample3 s = p->nominal(t);
      vmax = vmax.cwiseMax(s.vel.cwiseAbs());
      amax = amax.cwiseMax(s.acc.cwiseAbs());
      qmin = qmin.cwiseMin(s.pos);
      qmax = qmax.cwiseMax(s.pos);
    }
    for (std::size_t j = 0; j < 3; ++j) {
      std::printf("%-9s joint %zu: q in [%7.2f, %7.2f] deg, peak %6.1f deg/s, %7.1f deg/s^2\n", b.name, j,
                  qmin[j] * kRadToDeg, qmax[j] * kRadToDeg, vmax[j] * kRadToDeg, amax[j] * kRadToDeg);
    }
  }
}

}  // namespace
}  // namespace llrr::firmware
