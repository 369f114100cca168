// The plant drives' command watchdog (hal/plant/plant_hardware.h), as the real drives and the
// emulator have it (hal/can_protocol/PROTOCOL.md): no command for command_timeout_ns while a
// drive's enable is requested latches kCommandTimeout at the timeout's instant and opens the
// bridge (dynamic braking). The instant is checked against a second plant, without a
// watchdog, that is told to disable at exactly that time.
#include <gtest/gtest.h>

#include <cmath>

#include "hal/plant/plant_hardware.h"

namespace llrr::hal {
namespace {

constexpr TimeNs kMs = 1'000'000;

PlantHardwareConfig config(TimeNs timeout_ns) {
  PlantHardwareConfig c;
  c.robot.gravity_m_s2 = {0.0, 0.0};
  c.enable_delay_ns = 2 * kMs;
  c.command_timeout_ns = timeout_ns;
  return c;
}

Command all(bool enable, float duty) {
  Command c;
  for (auto& j : c.joints) {
    j.enable = enable;
    j.duty = duty;
  }
  return c;
}

// Runs 1 kHz read/write cycles of `cmd` from t0 to t1 (exclusive).
void cycles(PlantHardware& p, TimeNs t0, TimeNs t1, const Command& cmd, Feedback& fb) {
  for (TimeNs t = t0; t < t1; t += kMs) {
    p.read(t, fb);
    p.write(t, t + kMs, cmd);
  }
}

TEST(PlantWatchdog, ALoopThatStopsCommandingTripsEveryEnabledDriveAtTheTimeout) {
  PlantHardware p(config(5 * kMs));
  ASSERT_TRUE(p.start());
  Feedback fb;
  cycles(p, 0, 100 * kMs, all(true, 0.3f), fb);  // enabled and moving
  for (std::size_t j = 0; j < kJointCount; ++j) ASSERT_TRUE(p.bridge_on(j));
  // The last write was at 99 ms: at 104 ms (5 ms later) nothing has happened yet ...
  p.read(104 * kMs, fb);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_TRUE(p.bridge_on(j));
    EXPECT_EQ(fb.joints[j].faults, 0u);
  }
  // ... past it every drive has latched the timeout and opened its bridge.
  p.read(120 * kMs, fb);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_FALSE(p.bridge_on(j));
    EXPECT_EQ(fb.joints[j].faults, drive_fault::kCommandTimeout);
    EXPECT_NE(fb.joints[j].status & status::kFault, 0u);
    EXPECT_EQ(fb.joints[j].status & status::kEnabled, 0u);
  }

  // The same run, without a watchdog, disabled by a write at exactly 104 ms: the limb moves
  // identically, so the bridges went off at the timeout's instant.
  PlantHardware q(config(0));
  ASSERT_TRUE(q.start());
  Feedback fq;
  cycles(q, 0, 100 * kMs, all(true, 0.3f), fq);
  q.read(104 * kMs, fq);
  q.write(104 * kMs, 105 * kMs, all(false, 0.0f));
  q.read(120 * kMs, fq);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    EXPECT_EQ(p.plant().state().q_rad[e], q.plant().state().q_rad[e]) << j;
    EXPECT_EQ(p.plant().state().qd_rad_s[e], q.plant().state().qd_rad_s[e]) << j;
  }
  // Braking: the disabled bridges short the windings, the joints slow down.
  PlantHardware r(config(5 * kMs));
  ASSERT_TRUE(r.start());
  Feedback fr;
  cycles(r, 0, 100 * kMs, all(true, 0.3f), fr);
  r.read(110 * kMs, fr);
  const double v0 = r.plant().state().qd_rad_s[1];
  r.read(200 * kMs, fr);
  EXPECT_LT(std::abs(r.plant().state().qd_rad_s[1]), 0.5 * std::abs(v0));
}

TEST(PlantWatchdog, LatchedUntilTheEnableIsReleasedAndRaised) {
  PlantHardware p(config(5 * kMs));
  ASSERT_TRUE(p.start());
  Feedback fb;
  cycles(p, 0, 50 * kMs, all(true, 0.1f), fb);
  p.read(60 * kMs, fb);
  ASSERT_EQ(fb.joints[0].faults, drive_fault::kCommandTimeout);
  // Commands resume with enable held: still latched, bridge off.
  cycles(p, 61 * kMs, 70 * kMs, all(true, 0.1f), fb);
  EXPECT_EQ(fb.joints[0].faults, drive_fault::kCommandTimeout);
  EXPECT_FALSE(p.bridge_on(0));
  // Released, then raised: cleared, enabled after the enable delay.
  cycles(p, 70 * kMs, 72 * kMs, all(false, 0.0f), fb);
  cycles(p, 72 * kMs, 80 * kMs, all(true, 0.1f), fb);
  EXPECT_EQ(fb.joints[0].faults, 0u);
  EXPECT_TRUE(p.bridge_on(0));
}

TEST(PlantWatchdog, NotArmedWithoutAnEnableRequestOrBeforeTheFirstCommand) {
  PlantHardware p(config(5 * kMs));
  ASSERT_TRUE(p.start());
  Feedback fb;
  // Reads alone (referencing, drives disabled): nothing to watch.
  for (TimeNs t = 0; t < 50 * kMs; t += kMs) p.read(t, fb);
  EXPECT_EQ(fb.joints[0].faults, 0u);
  // Commands with enable low, then silence: a disabled drive does not trip.
  cycles(p, 50 * kMs, 60 * kMs, all(false, 0.0f), fb);
  p.read(100 * kMs, fb);
  for (std::size_t j = 0; j < kJointCount; ++j) EXPECT_EQ(fb.joints[j].faults, 0u);
  // A watchdog of 0 never trips.
  PlantHardware off(config(0));
  ASSERT_TRUE(off.start());
  cycles(off, 0, 20 * kMs, all(true, 0.1f), fb);
  off.read(500 * kMs, fb);
  EXPECT_EQ(fb.joints[0].faults, 0u);
  EXPECT_TRUE(off.bridge_on(0));
}

}  // namespace
}  // namespace llrr::hal
