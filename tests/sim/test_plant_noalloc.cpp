// Plant::step and RigidModel::compute must not allocate: the global operator new of this
// test binary counts every call.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "sim/plant/plant.h"

namespace {
std::atomic<long> g_news{0};
}

// noinline: GCC otherwise inlines the free() of a replaced delete next to a call of the
// replaced new and warns of a mismatched pair (-Wmismatched-new-delete), which they are not.
[[gnu::noinline]] void* operator new(std::size_t n) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
[[gnu::noinline]] void* operator new[](std::size_t n) { return operator new(n); }
[[gnu::noinline]] void operator delete(void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete(void* p, std::size_t) noexcept { std::free(p); }
[[gnu::noinline]] void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace llrr::sim {
namespace {

// The counter works (else the test below proves nothing). A direct call of the allocation
// function, which unlike a new-expression the compiler may not elide.
TEST(PlantNoAlloc, CounterSeesAllocations) {
  const long before = g_news.load();
  void* volatile p = ::operator new(64);
  ::operator delete(p);
  EXPECT_EQ(g_news.load() - before, 1);
}

TEST(PlantNoAlloc, StepDoesNotAllocate) {
  Plant plant(RobotParams{}, PlantOptions{});
  plant.reset(PlantState{Vec3(-1.5, 0.05, 0.0), Vec3::Zero(), Vec3::Zero()});
  RigidTerms terms;
  const long before = g_news.load();
  for (int k = 0; k < 20000; ++k) {
    // Stuck, breaking away and slipping phases all pass through step().
    plant.set_voltage(Vec3(k < 10000 ? 0.5 : 6.0, 0.0, k % 2000 < 1000 ? -2.0 : 2.0));
    plant.step();
    plant.model().compute(plant.state().q_rad, plant.state().qd_rad_s, terms);
  }
  EXPECT_EQ(g_news.load() - before, 0);
  EXPECT_NE(plant.state().q_rad[0], -1.5);
}

}  // namespace
}  // namespace llrr::sim
