// read() and write() of the plant backend never allocate, with every world feature and hook
// at work: incremental encoders, joint sensors with noise, stuck, jump and a noise burst, the
// e-stop. The test binary counts every heap allocation (tests/support/allocation_counter.h).
#include <gtest/gtest.h>

#include <memory>

#include "hal/plant/plant_hardware.h"
#include "tests/support/allocation_counter.h"

namespace llrr::hal {
namespace {

constexpr TimeNs kMs = 1'000'000;

TEST(PlantWorldNoAlloc, CounterSeesAllocations) {
  llrr::test::CountAllocations counter;
  void* volatile p = ::operator new(64);
  ::operator delete(p);
  EXPECT_EQ(counter.count(), 1u);
}

TEST(PlantWorldNoAlloc, ReadWriteAndHooksDoNotAllocate) {
  auto w = std::make_shared<sim::World>();
  w->start.random = true;
  w->start.range_rad = 0.1;
  for (auto& s : w->joint_sensors) s.noise_rad = 0.001;
  w->encoder_start_counts = {7, -7, 1 << 30};
  PlantHardwareConfig cfg;
  cfg.current_noise_A = 0.02;
  cfg.initial_q_rad = sim::Vec3(-0.2, -0.3, 1.57);
  cfg.world = w;
  PlantHardware hw(cfg);
  Feedback fb;
  Command cmd;
  for (auto& j : cmd.joints) j.enable = true;
  std::int64_t sensor_samples = 0;
  llrr::test::CountAllocations counter;
  for (int k = 0; k < 3000; ++k) {
    const TimeNs t = k * kMs;
    if (k == 500) hw.joint_sensor_stuck(0);
    if (k == 800) hw.joint_sensor_jump(1, 0.1);
    if (k == 1000) hw.joint_sensor_noise_burst(2, 0.02, 0.5);
    if (k == 2500) hw.set_estop(true);
    for (std::size_t j = 0; j < kJointCount; ++j) cmd.joints[j].duty = k % 400 < 200 ? 0.3f : -0.3f;
    hw.write(t, t + kMs, cmd);
    hw.read(t + kMs, fb);
    for (const auto& j : fb.joints) sensor_samples += j.joint_sensor_fresh ? 1 : 0;
  }
  EXPECT_EQ(counter.count(), 0u);
  EXPECT_EQ(sensor_samples, 3 * 3000 / 5);  // the features were exercised, not skipped
  EXPECT_TRUE(fb.estop_pressed);
}

static_assert(noexcept(std::declval<PlantHardware&>().read(0, std::declval<Feedback&>())));
static_assert(noexcept(std::declval<PlantHardware&>().write(0, 0, std::declval<const Command&>())));
static_assert(noexcept(std::declval<PlantHardware&>().joint_sensor_stuck(0)));
static_assert(noexcept(std::declval<PlantHardware&>().joint_sensor_jump(0, 0.0)));
static_assert(noexcept(std::declval<PlantHardware&>().joint_sensor_noise_burst(0, 0.0, 0.0)));

}  // namespace
}  // namespace llrr::hal
