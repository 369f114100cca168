// The supervisor runs in the cycle: no allocation, no exceptions, whatever happens.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>
#include <type_traits>
#include <utility>

#include "firmware/safety/command_gate.h"
#include "firmware/safety/supervisor.h"
#include "tests/safety/synthetic_world.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Counts every allocation of this test binary.
void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace llrr::firmware {
namespace {

static_assert(noexcept(std::declval<Supervisor&>().update(std::declval<const SupervisorInput&>())));
static_assert(noexcept(std::declval<Supervisor&>().request_enable()));
static_assert(noexcept(std::declval<Supervisor&>().request_run()));
static_assert(noexcept(std::declval<Supervisor&>().request_stop()));
static_assert(noexcept(std::declval<Supervisor&>().request_disable()));
static_assert(noexcept(std::declval<Supervisor&>().reset()));
static_assert(noexcept(make_command(std::declval<const SupervisorVerdict&>(),
                                    std::declval<const ControlOutput&>(), 24.0)));

TEST(SupervisorRealtime, CountingAllocatorSeesAllocations) {
  // The counter itself works (else the next test could not fail).
  const long before = g_allocations.load();
  auto* p = new int(3);
  EXPECT_EQ(g_allocations.load(), before + 1);
  delete p;
}

TEST(SupervisorRealtime, NoAllocationThroughEveryStateAndAFullLog) {
  auto* w = new test::SyntheticWorld();  // built before counting
  const long before = g_allocations.load();
  for (int rep = 0; rep < 60; ++rep) {  // more faults than the log holds
    if (!w->run()) break;
    w->qd_rad_s << 0.0, 0.3, 0.0;
    w->steps(30);
    w->freeze(1);
    w->steps(25);  // frozen encoder fault
    w->frozen[1] = false;
    w->qd_rad_s.setZero();
    w->q_rad.setZero();
    w->estop = true;
    w->steps(3);
    w->estop = false;
    w->steps(3);
    if (!w->sup.reset()) break;
    const hal::Command cmd = make_command(w->verdict, w->output, 24.0);
    (void)cmd;
  }
  const long during = g_allocations.load() - before;
  EXPECT_EQ(w->sup.counters().resets, 60u) << "the scenario must really cycle";
  EXPECT_EQ(w->sup.fault_count(), Supervisor::kFaultLogCapacity);
  EXPECT_GT(w->sup.dropped_fault_count(), 0u);
  delete w;
  EXPECT_EQ(during, 0);
}

}  // namespace
}  // namespace llrr::firmware
