// The frozen-encoder detector on its own: the back-EMF integral against known motor physics.
#include <gtest/gtest.h>

#include <cmath>

#include "firmware/safety/frozen_encoder.h"
#include "tests/safety/synthetic_world.h"

namespace llrr::firmware {
namespace {

constexpr double kDt = 1e-3;

FrozenEncoderDetector detector(bool with_model = true) {
  FrozenEncoderDetector d;
  d.configure(FrozenEncoderDetector::Settings{20, 0.05, 0.005},
              with_model ? test::test_motor() : MotorModel{});
  return d;
}

TEST(FrozenEncoder, BackEmfIntegralRecoversTheTravelWhileTheCountsStand) {
  const MotorModel m = test::test_motor();
  FrozenEncoderDetector d = detector();
  const double qd = 0.7, i = 3.0;
  d.update(true, 100, qd, i, std::nan(""), kDt);  // seeds the window
  for (int k = 1; k <= 30; ++k) {
    d.update(true, 100, qd, i, m.resistance_Ohm * i + m.back_emf_V_s * m.gear_ratio * qd, kDt);
    EXPECT_NEAR(d.back_emf_motion_rad(), k * kDt * qd, 1e-9) << k;
    EXPECT_EQ(d.frozen(), k >= 20) << k;
  }
}

TEST(FrozenEncoder, InductiveCurrentRiseIsNotMistakenForMotion) {
  // Joint standing still while the controller ramps the current up: U = R i + L di/dt.
  const MotorModel m = test::test_motor();
  FrozenEncoderDetector d = detector();
  d.update(true, 7, 0.4, 0.0, 0.0, kDt);
  double i_prev = 0.0;
  for (int k = 1; k <= 100; ++k) {
    const double i = std::fmin(8.0, 0.5 * k);
    const double u = m.resistance_Ohm * 0.5 * (i + i_prev) + m.inductance_H * (i - i_prev) / kDt;
    d.update(true, 7, 0.4, i, u, kDt);
    i_prev = i;
    EXPECT_NEAR(d.back_emf_motion_rad(), 0.0, 1e-9) << k;
    EXPECT_FALSE(d.frozen()) << k;
  }
  EXPECT_EQ(d.unchanged_cycles(), 100);
}

TEST(FrozenEncoder, ChangingCountsSlowReferenceOrUnknownVoltageRestartTheWindow) {
  const MotorModel m = test::test_motor();
  const double u_moving = m.back_emf_V_s * m.gear_ratio * 1.0;  // 1 rad/s at zero current
  FrozenEncoderDetector d = detector();
  d.update(true, 0, 1.0, 0.0, u_moving, kDt);
  for (int k = 0; k < 15; ++k) d.update(true, 0, 1.0, 0.0, u_moving, kDt);
  EXPECT_EQ(d.unchanged_cycles(), 15);
  d.update(true, 1, 1.0, 0.0, u_moving, kDt);  // the counts moved
  EXPECT_EQ(d.unchanged_cycles(), 0);
  for (int k = 0; k < 15; ++k) d.update(true, 1, 1.0, 0.0, u_moving, kDt);
  d.update(true, 1, 0.01, 0.0, u_moving, kDt);  // reference at rest
  EXPECT_EQ(d.unchanged_cycles(), 0);
  for (int k = 0; k < 15; ++k) d.update(true, 1, 1.0, 0.0, u_moving, kDt);
  d.update(true, 1, 1.0, 0.0, std::nan(""), kDt);  // bridge state unknown
  EXPECT_EQ(d.unchanged_cycles(), 0);
  for (int k = 0; k < 15; ++k) d.update(false, 1, 1.0, 0.0, u_moving, kDt);
  EXPECT_EQ(d.unchanged_cycles(), 0) << "cycles without a sample prove nothing";
}

TEST(FrozenEncoder, WithoutAModelCountsAloneDecide) {
  FrozenEncoderDetector d = detector(false);
  EXPECT_FALSE(d.cross_checked());
  d.update(true, 5, 0.3, 0.0, std::nan(""), kDt);
  for (int k = 1; k <= 20; ++k) {
    d.update(true, 5, 0.3, 0.0, std::nan(""), kDt);
    EXPECT_EQ(d.frozen(), k >= 20) << k;
  }
}

}  // namespace
}  // namespace llrr::firmware
