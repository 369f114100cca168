// The supervisor runs in the cycle: no allocation, no exceptions, whatever happens.
#include <gtest/gtest.h>

#include <memory>
#include <type_traits>
#include <utility>

#include "firmware/referencing/joint_sensor_referencing.h"
#include "firmware/safety/command_gate.h"
#include "firmware/safety/supervisor.h"
#include "tests/safety/synthetic_world.h"
#include "tests/support/allocation_counter.h"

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
  llrr::test::CountAllocations counter;
  void* volatile p = ::operator new(16);  // a direct call: unlike a new-expression, never elided
  EXPECT_EQ(counter.count(), 1u);
  ::operator delete(p);
}

TEST(SupervisorRealtime, NoAllocationThroughEveryStateAndAFullLog) {
  auto* w = new test::SyntheticWorld();  // built before counting
  auto counter = std::make_unique<llrr::test::CountAllocations>();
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
  const std::uint64_t during = counter->count();
  counter.reset();
  EXPECT_EQ(w->sup.counters().resets, 60u) << "the scenario must really cycle";
  EXPECT_EQ(w->sup.fault_count(), Supervisor::kFaultLogCapacity);
  EXPECT_GT(w->sup.dropped_fault_count(), 0u);
  delete w;
  EXPECT_EQ(during, 0u);
}

// The joint-sensor cross-check and the referencing run in the cycle's rules too.
TEST(SupervisorRealtime, NoAllocationInReferencingAndTheJointSensorCrossCheck) {
  JointSensorGeometry g;
  g.present = true;
  for (auto& j : g.joints) j.tolerance_rad = 0.02;
  auto* w = new test::SyntheticWorld(SafetyLimits{}, true, g);
  auto* ref = new JointSensorReferencer();
  ref->configure(g, EstimatorConfig{});
  auto counter = std::make_unique<llrr::test::CountAllocations>();
  for (int k = 0; k < 10; ++k) {
    w->step();
    (void)ref->update(w->fb);
  }
  const bool referenced = ref->done();
  for (int rep = 0; rep < 40; ++rep) {
    if (!w->run()) break;
    w->qd_rad_s << 0.0, 0.2, 0.0;
    w->steps(20);
    w->js_offset_rad[1] = 0.05;  // mismatch
    w->steps(10);
    w->js_offset_rad[1] = 0.0;
    w->js_not_ok[2] = true;  // lost
    w->steps(10);
    w->js_not_ok[2] = false;
    w->qd_rad_s.setZero();
    w->q_rad.setZero();
    // The knee (and the ankle) are cut, hip held: past the controlled stop into the hold.
    w->steps(400);
    if (!w->sup.reset()) break;
  }
  const std::uint64_t during = counter->count();
  counter.reset();
  EXPECT_TRUE(referenced);
  EXPECT_EQ(w->sup.counters().resets, 40u) << "the scenario must really cycle";
  delete ref;
  delete w;
  EXPECT_EQ(during, 0u);
}

}  // namespace
}  // namespace llrr::firmware
