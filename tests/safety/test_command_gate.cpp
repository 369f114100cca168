// The command gate: a blocked verdict or a non-finite voltage never becomes a duty.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/safety/command_gate.h"

namespace llrr::firmware {
namespace {

SupervisorVerdict allowed() {
  SupervisorVerdict v;
  v.drives_enabled = true;
  v.output_allowed = true;
  return v;
}

TEST(CommandGate, PassesAllowedOutputAsClampedDuty) {
  ControlOutput out;
  out.voltage_V << 12.0, -6.0, 30.0;
  const hal::Command c = make_command(allowed(), out, 24.0);
  EXPECT_FLOAT_EQ(c.joints[0].duty, 0.5f);
  EXPECT_FLOAT_EQ(c.joints[1].duty, -0.25f);
  EXPECT_FLOAT_EQ(c.joints[2].duty, 1.0f);
  for (const auto& j : c.joints) EXPECT_TRUE(j.enable);
}

TEST(CommandGate, BlockedVerdictGivesZeroDuty) {
  ControlOutput out;
  out.voltage_V << 12.0, -6.0, 3.0;
  SupervisorVerdict v = allowed();
  v.output_allowed = false;  // e.g. the first cycle after enabling: bridges on, zero duty
  hal::Command c = make_command(v, out, 24.0);
  for (const auto& j : c.joints) {
    EXPECT_EQ(j.duty, 0.0f);
    EXPECT_TRUE(j.enable);
  }
  v.drives_enabled = false;
  v.output_allowed = true;  // inconsistent verdict: still nothing goes out
  c = make_command(v, out, 24.0);
  for (const auto& j : c.joints) {
    EXPECT_EQ(j.duty, 0.0f);
    EXPECT_FALSE(j.enable);
  }
}

TEST(CommandGate, NonFiniteVoltageOrSupplyGivesZeroDuty) {
  ControlOutput out;
  out.voltage_V << std::numeric_limits<double>::quiet_NaN(), 6.0,
      -std::numeric_limits<double>::infinity();
  hal::Command c = make_command(allowed(), out, 24.0);
  EXPECT_EQ(c.joints[0].duty, 0.0f);
  EXPECT_FLOAT_EQ(c.joints[1].duty, 0.25f);
  EXPECT_EQ(c.joints[2].duty, 0.0f);
  c = make_command(allowed(), out, std::numeric_limits<double>::quiet_NaN());
  for (const auto& j : c.joints) EXPECT_EQ(j.duty, 0.0f);
  c = make_command(allowed(), out, 0.0);
  for (const auto& j : c.joints) EXPECT_EQ(j.duty, 0.0f);
}

}  // namespace
}  // namespace llrr::firmware
