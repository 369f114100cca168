// sample(), request_stop() and finished() must not allocate: count every operator new.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/exercise/exercise.h"
#include "firmware/exercise/exercise_player.h"
#include "tests/support/allocation_counter.h"

namespace llrr::firmware {
namespace {

TEST(ExerciseRealTime, SampleAndStopDoNotAllocate) {
  const Posture posture = Posture::supine();
  const ExerciseLimits limits = default_exercise_limits(posture);
  for (const char* name : {"cpm-knee", "gait"}) {
    const Exercise ex = load_exercise(name);
    auto p = compile_exercise(ex, posture, limits, posture.to_model_rad(Vec3(0.05, 0.1, 0.0)));
    ReferenceSource& src = *p;
    llrr::test::CountAllocations counter;
    double checksum = 0.0;
    for (int i = 0; i < 4000; ++i) {
      const double t = i * 1e-3;
      if (i == 3000) src.request_stop(t);
      checksum += src.sample(t).q_rad.sum();
      checksum += src.finished(t) ? 1.0 : 0.0;
    }
    EXPECT_EQ(counter.count(), 0u) << name;
    EXPECT_TRUE(std::isfinite(checksum));
  }
  // The counter works: building a player does allocate.
  llrr::test::CountAllocations counter;
  auto p = compile_exercise(load_exercise("cpm-knee"), posture, limits, posture.to_model_rad(Vec3::Zero()));
  EXPECT_GT(counter.count(), 0u);
}

}  // namespace
}  // namespace llrr::firmware
