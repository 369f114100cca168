#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "hal/plant/plant_hardware.h"

namespace llrr::hal {
namespace {

constexpr TimeNs kMs = 1'000'000;

PlantHardwareConfig zero_gravity_config() {
  PlantHardwareConfig c;
  c.robot.gravity_m_s2 = {0.0, 0.0};
  c.enable_delay_ns = 3 * kMs;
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

TEST(PlantSensors, EncoderCountsFollowGeometryAndWrap) {
  plant::EncoderModel e;
  e.counts_per_motor_rev = 4096;
  e.gear_ratio = 19.0;
  // One joint revolution is Kg motor revolutions: 19 * 4096 counts.
  EXPECT_EQ(plant::encoder_counts(e, 2.0 * std::numbers::pi), 19 * 4096);
  e.direction = -1;
  e.zero_offset_counts = 100;
  EXPECT_EQ(plant::encoder_counts(e, 2.0 * std::numbers::pi), 100 - 19 * 4096);
  // Near the int32 edge the count wraps like a 32-bit hardware counter.
  e.direction = 1;
  e.zero_offset_counts = 2147483647;
  EXPECT_EQ(plant::encoder_counts(e, 2.0 * std::numbers::pi / (19.0 * 4096.0)), -2147483647 - 1);
  EXPECT_NEAR(plant::encoder_angle_rad(e, plant::encoder_counts(e, 0.3)), 0.3, 2.0 * std::numbers::pi / (19 * 4096));
}

TEST(PlantSensors, CurrentQuantisationAndSeededNoise) {
  EXPECT_FLOAT_EQ(plant::quantize_current(1.234, 0.01), 1.23f);
  EXPECT_FLOAT_EQ(plant::quantize_current(-0.006, 0.01), -0.01f);
  plant::NoiseSource a(7), b(7), c(8);
  double sum = 0.0, sum2 = 0.0;
  bool differs = false;
  for (int i = 0; i < 20000; ++i) {
    const double x = a.gaussian();
    EXPECT_EQ(x, b.gaussian());
    differs = differs || x != c.gaussian();
    sum += x;
    sum2 += x * x;
  }
  EXPECT_TRUE(differs);
  EXPECT_NEAR(sum / 20000.0, 0.0, 0.03);
  EXPECT_NEAR(sum2 / 20000.0, 1.0, 0.05);
}

TEST(PlantHardware, EnableIsDelayedAndReleaseIsImmediate) {
  PlantHardware hw(zero_gravity_config());
  Feedback fb;
  ASSERT_EQ(hw.read(0, fb), IoStatus::kOk);
  for (const auto& j : fb.joints) {
    EXPECT_EQ(j.status, status::kReady | status::kMotorPower);
    EXPECT_TRUE(j.fresh);
    EXPECT_EQ(j.sample_time_ns, 0);
  }
  hw.write(0, kMs, all(true, 0.0f));
  hw.read(2 * kMs, fb);
  EXPECT_EQ(fb.joints[0].status & status::kEnabled, 0);
  hw.read(3 * kMs, fb);
  EXPECT_NE(fb.joints[0].status & status::kEnabled, 0);
  hw.write(3 * kMs, 4 * kMs, all(false, 0.0f));
  hw.read(4 * kMs, fb);
  EXPECT_EQ(fb.joints[0].status & status::kEnabled, 0);
}

TEST(PlantHardware, DutyTimesSupplyDrivesTheJointAndAFloatingBridgeDoesNotBrake) {
  PlantHardwareConfig cfg = zero_gravity_config();
  cfg.enable_delay_ns = 0;
  cfg.brake_when_disabled = false;
  PlantHardware hw(cfg);
  Feedback fb;
  hw.read(0, fb);
  hw.write(0, kMs, all(true, 0.5f));
  TimeNs t = 0;
  for (int k = 1; k <= 300; ++k) {
    t = k * kMs;
    hw.read(t, fb);
    hw.write(t, t + kMs, all(true, 0.5f));
  }
  // 12 V on the terminals: moving forward, terminal voltage is what we asked for.
  EXPECT_DOUBLE_EQ(hw.applied_voltage_V(1), 12.0);
  const double qd = hw.plant().state().qd_rad_s[1];
  EXPECT_GT(qd, 0.5);
  EXPECT_GT(fb.joints[1].encoder_counts, 0);
  // Steady state of the drive: U = R i + Ke Kg qd, i.e. a positive current below U / R.
  EXPECT_GT(fb.joints[1].current_A, 0.0f);
  EXPECT_LT(fb.joints[1].current_A, 10.0f);
  // Disable: the open bridge lets the current die out within a few L/R (2.2 ms) and applies
  // no braking: the terminal voltage is the back-EMF, not zero.
  hw.write(t, t + kMs, all(false, 0.5f));
  hw.read(t + 20 * kMs, fb);
  EXPECT_NEAR(fb.joints[1].current_A, 0.0f, 0.011f);
  const auto& d = cfg.robot.drives[1];
  // (held at the back-EMF of the start of the last 0.1 ms step, while friction slows the joint)
  const double emf_V = d.back_emf_V_s * d.gear_ratio * hw.plant().state().qd_rad_s[1];
  EXPECT_NEAR(hw.applied_voltage_V(1), emf_V, 0.01 * std::fabs(emf_V));
  EXPECT_GT(std::fabs(hw.applied_voltage_V(1)), 0.1);
}

TEST(PlantHardware, DriveFaultIsStickyUntilEnableIsReleasedAndRaised) {
  PlantHardwareConfig cfg = zero_gravity_config();
  cfg.enable_delay_ns = 0;
  PlantHardware hw(cfg);
  Feedback fb;
  hw.read(0, fb);
  hw.write(0, kMs, all(true, 0.0f));
  hw.read(kMs, fb);
  ASSERT_NE(fb.joints[2].status & status::kEnabled, 0);
  hw.set_drive_fault(2, drive_fault::kInternal);
  hw.read(2 * kMs, fb);
  EXPECT_EQ(fb.joints[2].faults, drive_fault::kInternal);
  EXPECT_NE(fb.joints[2].status & status::kFault, 0);
  EXPECT_EQ(fb.joints[2].status & status::kEnabled, 0);
  EXPECT_NE(fb.joints[0].status & status::kEnabled, 0);  // the others carry on
  hw.write(2 * kMs, 3 * kMs, all(true, 0.0f));  // holding enable does not clear it
  hw.read(3 * kMs, fb);
  EXPECT_EQ(fb.joints[2].faults, drive_fault::kInternal);
  hw.write(3 * kMs, 4 * kMs, all(false, 0.0f));
  hw.write(4 * kMs, 5 * kMs, all(true, 0.0f));
  hw.read(5 * kMs, fb);
  EXPECT_EQ(fb.joints[2].faults, 0);
  EXPECT_NE(fb.joints[2].status & status::kEnabled, 0);
}

TEST(PlantHardware, HooksReachTheFeedback) {
  PlantHardware hw(zero_gravity_config());
  Feedback fb;
  hw.read(0, fb);
  const std::int32_t c0 = fb.joints[0].encoder_counts;
  hw.inject_encoder_offset(0, 1234);
  hw.force_current_reading(1, 30.0);
  hw.set_estop(true);
  hw.drop_feedback(2, true);
  hw.read(kMs, fb);
  EXPECT_EQ(fb.joints[0].encoder_counts, c0 + 1234);
  EXPECT_FLOAT_EQ(fb.joints[1].current_A, 30.0f);
  EXPECT_TRUE(fb.estop_pressed);
  EXPECT_EQ(fb.joints[0].status & status::kReady, 0);  // e-stop cuts drive power
  EXPECT_EQ(fb.joints[0].status & status::kMotorPower, 0);
  EXPECT_NE(fb.joints[0].status & status::kSafeTorqueOff, 0);
  EXPECT_FALSE(fb.joints[2].fresh);
  EXPECT_EQ(fb.joints[2].sample_time_ns, 0);
  EXPECT_TRUE(fb.joints[1].fresh);
}

TEST(PlantHardware, FrozenEncoderHoldsWhileTheJointMoves) {
  PlantHardwareConfig cfg = zero_gravity_config();
  cfg.enable_delay_ns = 0;
  PlantHardware hw(cfg);
  Feedback fb;
  hw.read(0, fb);
  hw.freeze_encoder(1, true);
  for (int k = 1; k <= 200; ++k) {
    hw.write(k * kMs, (k + 1) * kMs, all(true, 0.5f));
    hw.read(k * kMs, fb);
  }
  EXPECT_GT(hw.plant().state().q_rad[1], 0.05);
  EXPECT_EQ(fb.joints[1].encoder_counts, 0);
  EXPECT_GT(fb.joints[0].encoder_counts, 0);
}

TEST(PlantHardware, ExternalTorqueMovesADisabledJoint) {
  PlantHardwareConfig cfg = zero_gravity_config();
  cfg.brake_when_disabled = false;
  PlantHardware hw(cfg);
  Feedback fb;
  hw.read(0, fb);
  hw.set_external_torque(2, 3.0);  // well above the 0.9 N m breakaway
  hw.read(200 * kMs, fb);
  EXPECT_GT(hw.plant().state().q_rad[2], 0.1);
  EXPECT_GT(fb.joints[2].encoder_counts, 0);
}

// The default disabled bridge shorts the windings: the back-EMF current brakes the joint, so
// a torque pushing a disabled joint settles at the analytic speed where it balances friction
// and braking: qd = (tau - Fc) / (b + Kg^2 Km Ke / R).
TEST(PlantHardware, DisabledBridgeBrakesDynamicallyByDefault) {
  PlantHardwareConfig cfg = zero_gravity_config();
  ASSERT_TRUE(cfg.brake_when_disabled);
  PlantHardware hw(cfg);
  Feedback fb;
  hw.read(0, fb);
  const double tau_Nm = 3.0;
  hw.set_external_torque(2, tau_Nm);
  hw.read(200 * kMs, fb);
  EXPECT_DOUBLE_EQ(hw.applied_voltage_V(2), 0.0);
  const auto& d = cfg.robot.drives[2];
  const double braking_Nm_s = d.gear_ratio * d.gear_ratio * d.torque_constant_Nm_A * d.back_emf_V_s / d.resistance_Ohm;
  const double expected_qd = (tau_Nm - d.coulomb_friction_Nm) / (d.viscous_friction_Nm_s + braking_Nm_s);
  EXPECT_NEAR(hw.plant().state().qd_rad_s[2], expected_qd, 0.005 * expected_qd);
  // The braking current flows against the motion: i = -Ke Kg qd / R.
  const double expected_i = -d.back_emf_V_s * d.gear_ratio * expected_qd / d.resistance_Ohm;
  EXPECT_NEAR(fb.joints[2].current_A, expected_i, 0.02);
}

TEST(PlantHardware, RunsAreDeterministic) {
  PlantHardwareConfig cfg = zero_gravity_config();
  cfg.current_noise_A = 0.05;
  cfg.noise_seed = 42;
  PlantHardware a(cfg), b(cfg);
  Feedback fa, fb;
  for (int k = 0; k < 100; ++k) {
    a.write(k * kMs, (k + 1) * kMs, all(true, 0.3f));
    b.write(k * kMs, (k + 1) * kMs, all(true, 0.3f));
    a.read(k * kMs, fa);
    b.read(k * kMs, fb);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      ASSERT_EQ(fa.joints[j].encoder_counts, fb.joints[j].encoder_counts);
      ASSERT_EQ(fa.joints[j].current_A, fb.joints[j].current_A);
    }
  }
}

}  // namespace
}  // namespace llrr::hal
