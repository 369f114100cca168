// sample(), request_stop() and finished() must not allocate: count every operator new.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "firmware/exercise/exercise.h"
#include "firmware/exercise/exercise_player.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace llrr::firmware {
namespace {

TEST(ExerciseRealTime, SampleAndStopDoNotAllocate) {
  const Posture posture = Posture::supine();
  const ExerciseLimits limits = default_exercise_limits(posture);
  for (const char* name : {"cpm-knee", "gait"}) {
    const Exercise ex = load_exercise(name);
    auto p = compile_exercise(ex, posture, limits, posture.to_model_rad(Vec3(0.05, 0.1, 0.0)));
    ReferenceSource& src = *p;
    const long before = g_allocations.load();
    double checksum = 0.0;
    for (int i = 0; i < 4000; ++i) {
      const double t = i * 1e-3;
      if (i == 3000) src.request_stop(t);
      checksum += src.sample(t).q_rad.sum();
      checksum += src.finished(t) ? 1.0 : 0.0;
    }
    const long after = g_allocations.load();
    EXPECT_EQ(after - before, 0) << name;
    EXPECT_TRUE(std::isfinite(checksum));
  }
  // The counter works: building a player does allocate.
  const long before = g_allocations.load();
  auto p = compile_exercise(load_exercise("cpm-knee"), posture, limits, posture.to_model_rad(Vec3::Zero()));
  EXPECT_GT(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace llrr::firmware
