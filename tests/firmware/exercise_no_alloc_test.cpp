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

// The limit-aware stop (bounds near the knee, so it is shortened and a joint may end at its
// bound) and a stop from the measured state allocate nothing either.
TEST(ExerciseRealTime, LimitAwareStopsDoNotAllocate) {
  const Posture posture = Posture::supine();
  ExerciseLimits limits = default_exercise_limits(posture);
  limits.stop.limits.active = true;
  for (auto& j : limits.stop.limits.joint) {
    j.min_rad = -2.5;
    j.max_rad = 2.5;
    j.brake_time_s = 0.1;
    j.predict_min_rad = -2.6;
    j.predict_max_rad = 2.6;
    j.budget_up_Nm = j.budget_down_Nm = 10.0;
    j.inertia_kg_m2 = {0.5, 0.2, 0.05};
  }
  auto p = compile_exercise(load_exercise("cpm-knee"), posture, limits, posture.to_model_rad(Vec3(0.05, 0.1, 0.0)));
  ReferenceSource& src = *p;
  llrr::test::CountAllocations counter;
  Sample3 at;
  at.pos = Vec3(0.0, 2.45, 0.0);
  at.vel = Vec3(0.5, 3.0, -1.0);
  const SoftStop near = SoftStop::from_state(at, limits.stop);
  src.request_stop_from(3.0, at.pos, at.vel);
  double checksum = near.eval(0.1).pos.sum() + src.sample(3.1).q_rad.sum();
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_LT(near.duration_s(), 0.25);  // the bound did shorten it
  EXPECT_TRUE(std::isfinite(checksum));
}

}  // namespace
}  // namespace llrr::firmware
