// The frozen-encoder detector on its own. Its physics (the back-EMF integral recovers the
// travel) is tested against the plant (sim::Plant through hal::PlantHardware: sampled and
// quantised current, RK4 electrical and mechanical dynamics, friction), never against its own
// equation; its window logic with scripted inputs.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/safety/frozen_encoder.h"
#include "tests/safety/plant_rig.h"
#include "hal/angle_counts.h"

namespace llrr::firmware {
namespace {

constexpr double kDt = 1e-3;

FrozenEncoderDetector detector(const MotorModel& m) {
  FrozenEncoderDetector d;
  d.configure(FrozenEncoderDetector::Settings{20, 0.05, 0.005}, m);
  return d;
}

// The estimate's error bound (quantised current, trapezoid of an exponentially relaxing
// current) is derived in PlantRig::frozen_travel_bound_rad().
TEST(FrozenEncoder, BackEmfIntegralRecoversThePlantsTravelWhileTheCountsStand) {
  test::PlantRig rig;
  ASSERT_TRUE(rig.configured);
  ASSERT_TRUE(rig.run());
  rig.move[1] = true;
  rig.qd_target_rad_s << 0.0, -0.5, 0.0;  // knee flexion
  for (int k = 0; k < 200; ++k) rig.step();
  const MotorModel m = rig.motor(1);
  FrozenEncoderDetector d = detector(m);
  rig.plant().freeze_encoder(1, true);
  rig.mark_window(1);
  const std::int32_t frozen_counts = rig.fb.joints[1].encoder_counts;
  d.update(true, frozen_counts, rig.qd_target_rad_s[1], rig.state.current_A[1], std::nan(""), kDt);  // seeds the window
  const double q0 = rig.truth().q_rad[1];
  for (int k = 1; k <= 40; ++k) {
    const double u = rig.applied_V[1];  // held over the period the next step simulates
    rig.step();
    ASSERT_EQ(rig.fb.joints[1].encoder_counts, frozen_counts);
    d.update(rig.fb.joints[1].fresh, rig.fb.joints[1].encoder_counts, rig.qd_target_rad_s[1], rig.state.current_A[1],
             u, kDt);
    const double travel = rig.truth().q_rad[1] - q0;
    EXPECT_NEAR(d.back_emf_motion_rad(), travel, rig.frozen_travel_bound_rad(1, k)) << k;
    // The 20th unchanged sample, with the joint really moving far beyond 5 mrad by then.
    if (k == 20) {
      ASSERT_GT(std::fabs(travel), 0.005 + rig.frozen_travel_bound_rad(1, k));
    }
    EXPECT_EQ(d.frozen(), k >= 20) << k;
  }
}

TEST(FrozenEncoder, InductiveCurrentRiseInAHeldJointIsNotMistakenForMotion) {
  // The knee held still (static friction and the patient's torque against the motor's) while
  // the current ramps to 8 A: its counts stand because it stands. U = R i + L di/dt; an
  // integral of U - R i without the L term would read L * 8 A / (Ke Kg) = 3.8 mrad of motion.
  test::PlantRig rig;
  ASSERT_TRUE(rig.run());
  const MotorModel m = rig.motor(1);
  const double torque_per_A = rig.board().robot.drives[1].torque_constant_Nm_A * m.gear_ratio;  // Kg Km
  rig.qd_target_rad_s << 0.0, 0.4, 0.0;  // the reference moves on
  FrozenEncoderDetector d = detector(m);
  d.update(true, rig.fb.joints[1].encoder_counts, 0.4, rig.state.current_A[1], std::nan(""), kDt);
  rig.mark_window(1);
  const double q0 = rig.truth().q_rad[1];
  double i_prev = 0.0;
  for (int k = 1; k <= 100; ++k) {
    const double i = std::fmin(8.0, 0.1 * k);
    rig.voltage_V[1] = m.resistance_Ohm * 0.5 * (i + i_prev) + m.inductance_H * (i - i_prev) / kDt;
    rig.plant().set_external_torque(1, -torque_per_A * 0.5 * (i + i_prev));
    const double u = rig.applied_V[1];
    rig.step();
    d.update(rig.fb.joints[1].fresh, rig.fb.joints[1].encoder_counts, 0.4, rig.state.current_A[1], u, kDt);
    i_prev = i;
    const double travel = rig.truth().q_rad[1] - q0;
    ASSERT_LT(std::fabs(travel), 1e-4) << "the knee was meant to stand, cycle " << k;
    EXPECT_NEAR(d.back_emf_motion_rad(), travel, rig.frozen_travel_bound_rad(1, k)) << k;
    EXPECT_FALSE(d.frozen()) << k;
  }
  EXPECT_GT(rig.state.current_A[1], 7.9);
  EXPECT_GE(d.unchanged_cycles(), 20) << "the counts stood: only the back-EMF told it apart";
}

// Window logic, with scripted inputs (the voltage is only an input here, not a physics claim).
TEST(FrozenEncoder, ChangingCountsSlowReferenceOrUnknownVoltageRestartTheWindow) {
  const MotorModel m = test::PlantRig().motor(0);
  const double u_moving = m.back_emf_V_s * m.gear_ratio * 1.0;
  FrozenEncoderDetector d = detector(m);
  d.update(true, 0, 1.0, 0.0, u_moving, kDt);
  for (int k = 0; k < 15; ++k) d.update(true, 0, 1.0, 0.0, u_moving, kDt);
  EXPECT_EQ(d.unchanged_cycles(), 15);
  d.update(true, 1, 1.0, 0.0, u_moving, kDt);  // one count: within the dither band
  EXPECT_EQ(d.unchanged_cycles(), 16);
  d.update(true, 2, 1.0, 0.0, u_moving, kDt);  // two counts from where the window began: moved
  EXPECT_EQ(d.unchanged_cycles(), 0);
  for (int k = 0; k < 15; ++k) d.update(true, 2, 1.0, 0.0, u_moving, kDt);
  d.update(true, 2, 0.01, 0.0, u_moving, kDt);  // reference at rest
  EXPECT_EQ(d.unchanged_cycles(), 0);
  for (int k = 0; k < 15; ++k) d.update(true, 2, 1.0, 0.0, u_moving, kDt);
  d.update(true, 2, 1.0, 0.0, std::nan(""), kDt);  // bridge state unknown
  EXPECT_EQ(d.unchanged_cycles(), 0);
  for (int k = 0; k < 15; ++k) d.update(false, 2, 1.0, 0.0, u_moving, kDt);
  EXPECT_EQ(d.unchanged_cycles(), 0) << "cycles without a sample prove nothing";
}

// A frozen encoder that toggles between two adjacent counts (a disc stopped on a line's edge):
// against the plant, the knee moving at 0.5 rad/s, the reported count alternating N, N + 1.
// It is caught at the same 20th sample as one that stands on N.
TEST(FrozenEncoder, APlusMinusOneDitherOfAFrozenEncoderIsCaught) {
  test::PlantRig rig;
  ASSERT_TRUE(rig.run());
  rig.move[1] = true;
  rig.qd_target_rad_s << 0.0, -0.5, 0.0;
  for (int k = 0; k < 200; ++k) rig.step();
  FrozenEncoderDetector d = detector(rig.motor(1));
  rig.plant().freeze_encoder(1, true);
  rig.mark_window(1);
  const std::int32_t n = rig.fb.joints[1].encoder_counts;
  d.update(true, n, rig.qd_target_rad_s[1], rig.state.current_A[1], std::nan(""), kDt);
  const double q0 = rig.truth().q_rad[1];
  for (int k = 1; k <= 40; ++k) {
    const double u = rig.applied_V[1];
    rig.step();
    const std::int32_t dithered = rig.fb.joints[1].encoder_counts + (k % 2);
    d.update(true, dithered, rig.qd_target_rad_s[1], rig.state.current_A[1], u, kDt);
    if (k == 20) {
      ASSERT_GT(std::fabs(rig.truth().q_rad[1] - q0), 0.005 + rig.frozen_travel_bound_rad(1, k));
    }
    EXPECT_EQ(d.frozen(), k >= 20) << k;
  }
  // The same dither at the int32 wrap (N = INT32_MAX, N + 1 wraps to INT32_MIN).
  FrozenEncoderDetector w = detector(rig.motor(1));
  const double u_moving = rig.motor(1).back_emf_V_s * rig.motor(1).gear_ratio * 0.5;
  w.update(true, 2147483647, 0.5, 0.0, std::nan(""), kDt);
  for (int k = 1; k <= 20; ++k) w.update(true, k % 2 ? -2147483647 - 1 : 2147483647, 0.5, 0.0, u_moving, kDt);
  EXPECT_TRUE(w.frozen());
}

// What the dither band must not catch: a joint that really moves, however slowly (one count
// per cycle: 0.08 rad/s, above the reference-speed gate), leaves the band every second
// sample; a standing joint whose count dithers shows no back-EMF travel.
TEST(FrozenEncoder, TheDitherBandDoesNotCatchARealSlowMotionOrAStandingJoint) {
  const MotorModel m = test::PlantRig().motor(1);
  const double qd = hal::encoder_rad_per_count(4096.0, m.gear_ratio) / kDt;  // one count per cycle
  FrozenEncoderDetector slow = detector(m);
  slow.update(true, 100, qd, 0.0, std::nan(""), kDt);
  for (int k = 1; k <= 200; ++k) {
    slow.update(true, 100 + k, qd, 0.0, m.back_emf_V_s * m.gear_ratio * qd, kDt);
    ASSERT_FALSE(slow.frozen()) << k;
    ASSERT_LE(slow.unchanged_cycles(), 1) << k;
  }
  FrozenEncoderDetector standing = detector(m);
  standing.update(true, 100, 0.5, 3.0, std::nan(""), kDt);
  for (int k = 1; k <= 100; ++k) {
    standing.update(true, 100 + (k % 2), 0.5, 3.0, m.resistance_Ohm * 3.0, kDt);  // U = R i: no back-EMF
    EXPECT_FALSE(standing.frozen()) << k;
  }
  EXPECT_GE(standing.unchanged_cycles(), 20) << "the band held: only the back-EMF told it apart";
}

TEST(FrozenEncoder, WithoutAModelCountsAloneDecide) {
  FrozenEncoderDetector d = detector(MotorModel{});
  EXPECT_FALSE(d.cross_checked());
  d.update(true, 5, 0.3, 0.0, std::nan(""), kDt);
  for (int k = 1; k <= 20; ++k) {
    d.update(true, 5, 0.3, 0.0, std::nan(""), kDt);
    EXPECT_EQ(d.frozen(), k >= 20) << k;
  }
}

}  // namespace
}  // namespace llrr::firmware
