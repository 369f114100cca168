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

static_assert(noexcept(std::declval<const CoastPredictor&>().predict(0, std::declval<const Vec3&>(),
                                                                      std::declval<const Vec3&>())));

// Fault 14's coast prediction runs every cycle a joint moves: with the controller's model
// configured, through a predicted crossing, its stop and hold, and the reset, nothing allocates;
// each prediction stays within its fixed number of steps.
TEST(SupervisorRealtime, NoAllocationInTheCoastPrediction) {
  auto* w = new test::SyntheticWorld();
  JointGeometry g = test::test_geometry();
  g.coast_model = sim::RobotParams{};
  ASSERT_TRUE(w->sup.configure(w->limits, g));
  ASSERT_TRUE(w->sup.coast().configured());
  auto counter = std::make_unique<llrr::test::CountAllocations>();
  int predicted = 0;
  for (int rep = 0; rep < 5; ++rep) {
    if (!w->run()) break;
    w->qd_rad_s << 2.9, -1.0, 2.0;
    for (int i = 0; i < 600 && !w->sup.latched(); ++i) w->step();
    if (w->sup.first_fault().code == FaultCode::kHardLimitPredicted) ++predicted;
    w->qd_rad_s.setZero();
    w->stop_finished = true;
    w->steps(5);
    w->stop_finished = false;
    w->q_rad.setZero();
    w->steps(2);
    if (!w->sup.reset()) break;
    w->steps(2);
  }
  const CoastPrediction p = w->sup.coast().predict(0, Vec3(0.3, -0.5, 1.2), Vec3(2.0, 0.0, 0.0));
  const std::uint64_t during = counter->count();
  counter.reset();
  EXPECT_EQ(predicted, 5) << "the scenario must really reach fault 14";
  EXPECT_LE(p.steps, CoastPredictor::kSteps);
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
