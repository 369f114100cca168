// Plant::step and RigidModel::compute must not allocate: the global operator new of this
// test binary counts every call.
#include <gtest/gtest.h>

#include "sim/plant/plant.h"
#include "tests/support/allocation_counter.h"

namespace llrr::sim {
namespace {

// The counter works (else the test below proves nothing). A direct call of the allocation
// function, which unlike a new-expression the compiler may not elide.
TEST(PlantNoAlloc, CounterSeesAllocations) {
  llrr::test::CountAllocations counter;
  void* volatile p = ::operator new(64);
  ::operator delete(p);
  EXPECT_EQ(counter.count(), 1u);
}

TEST(PlantNoAlloc, StepDoesNotAllocate) {
  Plant plant(RobotParams{}, PlantOptions{});
  plant.reset(PlantState{Vec3(-1.5, 0.05, 0.0), Vec3::Zero(), Vec3::Zero()});
  RigidTerms terms;
  llrr::test::CountAllocations counter;
  for (int k = 0; k < 20000; ++k) {
    // Stuck, breaking away and slipping phases all pass through step().
    plant.set_voltage(Vec3(k < 10000 ? 0.5 : 6.0, 0.0, k % 2000 < 1000 ? -2.0 : 2.0));
    plant.step();
    plant.model().compute(plant.state().q_rad, plant.state().qd_rad_s, terms);
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_NE(plant.state().q_rad[0], -1.5);
}

}  // namespace
}  // namespace llrr::sim
