// Plant::step and RigidModel::compute must not allocate: the global operator new of this
// test binary counts every call.
#include <gtest/gtest.h>

#include "sim/plant/plant.h"
#include "sim/world/plant_world.h"
#include "sim/world/world_yaml.h"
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

// The same in the spastic world: leg, end stops, thermal model, passive and spastic torques,
// an effort script, driven through the stops and the catches.
TEST(PlantNoAlloc, StepInAWorldDoesNotAllocate) {
  World w = load_world(std::string(LLRR_SOURCE_DIR) + "/boards/sim/worlds/spastic.yaml");
  w.patient.effort[0].time.count = 2;
  w.patient.effort[0].time.x = {0.0, 1.0};
  w.patient.effort[0].time.torque_Nm = {0.0, 2.0};
  w.patient.effort[0].assist_gain_Nm_s_rad = 0.5;
  Plant plant(plant_robot_params(w), PlantOptions{}, environment_from(w));
  plant.reset(PlantState{Vec3(-1.5, -2.18, 1.5), Vec3::Zero(), Vec3::Zero()});  // knee 3 deg off its stop
  llrr::test::CountAllocations counter;
  for (int k = 0; k < 20000; ++k) {
    // The knee pushed into its flexion stop, then swung both ways.
    plant.set_voltage(Vec3(k % 4000 < 2000 ? 12.0 : -12.0, k < 5000 || k % 3000 < 1500 ? -20.0 : 20.0, 8.0));
    plant.step();
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_GT(plant.end_stop_peak_torque_Nm()[1], 0.0);
  EXPECT_GT(plant.spasticity_catch_count()[1], 0u);
  EXPECT_GT(plant.peak_winding_temperature_C().maxCoeff(), 25.0);
}

}  // namespace
}  // namespace llrr::sim
