// PidController against a first-order plant integrated exactly in the test:
//   T y' = -y + b u   (exact ZOH discretisation at the 1 kHz control period).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <limits>

#include "firmware/control/pid_controller.h"

namespace llrr::firmware {
namespace {

constexpr double kDt = 1e-3;

struct FirstOrderPlant {
  double T_s, b;
  double y = 0.0;
  void step(double u, double load = 0.0) {  // load: an input disturbance in volts
    const double a = std::exp(-kDt / T_s);
    y = a * y + (1.0 - a) * b * (u + load);
  }
};

PidConfig pi_config(double kp, double ki) {
  PidConfig c;
  c.kp_V_rad = {kp, kp, kp};
  c.ki_V_rad_s = {ki, ki, ki};
  c.kd_V_s_rad = {0.0, 0.0, 0.0};
  c.kv_V_s_rad = {0.0, 0.0, 0.0};
  c.ka_V_s2_rad = {0.0, 0.0, 0.0};
  c.integrator_limit_V = {100.0, 100.0, 100.0};
  return c;
}

JointState state_at(double y) {
  JointState s;
  s.q_rad.setConstant(y);
  return s;
}

Reference ref_at(double r) {
  Reference ref;
  ref.q_rad.setConstant(r);
  return ref;
}

TEST(PidController, PoleZeroCancellingPiGivesFirstOrderStep) {
  // ki / kp = 1 / T puts the controller zero on the plant pole: the closed loop is exactly
  // y / r = 1 / (tau_c s + 1) with tau_c = T / (b kp) in continuous time.
  const double T = 0.2, b = 2.0, kp = 2.0, ki = kp / T;
  const double tau_c = T / (b * kp);  // 50 ms
  PidController pid(pi_config(kp, ki), 1e6);
  FirstOrderPlant plant{T, b};
  pid.reset(state_at(0.0));
  const double r = 0.1;
  double y_max = 0.0, t10 = -1.0, t90 = -1.0, worst = 0.0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * kDt;
    // The discrete loop lags the continuous one by about one sample (ZOH + compute order):
    // bounded by 1.5 periods of the continuous response's steepest slope r / tau_c.
    worst = std::max(worst, std::abs(plant.y - r * (1.0 - std::exp(-t / tau_c))));
    if (t10 < 0 && plant.y >= 0.1 * r) t10 = t;
    if (t90 < 0 && plant.y >= 0.9 * r) t90 = t;
    y_max = std::max(y_max, plant.y);
    const ControlOutput out = pid.update(state_at(plant.y), ref_at(r), kDt);
    plant.step(out.voltage_V[0]);
  }
  EXPECT_LE(worst, 1.5 * kDt / tau_c * r);
  EXPECT_NEAR(t90 - t10, tau_c * std::log(9.0), 2.0 * kDt);  // first-order rise time
  // The continuous design has no overshoot; the sampled loop's zero (1 - dt/T) misses the
  // ZOH plant pole exp(-dt/T) by ~(dt/T)^2 / 2, leaving a residue of order
  // (dt/T)(dt/tau_c) = 1e-4 r that decays with the plant's own time constant.
  EXPECT_LE(y_max, r * (1.0 + 1e-4));
  EXPECT_NEAR(plant.y, r, 1e-6 * r);  // integral: no steady error
}

TEST(PidController, IntegratorRejectsConstantLoad) {
  const double T = 0.2, b = 2.0, kp = 2.0, ki = kp / T;
  PidController pid(pi_config(kp, ki), 1e6);
  FirstOrderPlant plant{T, b};
  pid.reset(state_at(0.0));
  for (int k = 0; k < 3000; ++k) {
    const ControlOutput out = pid.update(state_at(plant.y), ref_at(0.1), kDt);
    plant.step(out.voltage_V[0], -0.3);
  }
  EXPECT_NEAR(plant.y, 0.1, 1e-6);
  // The integrator holds the whole steady input, r / b, plus the load it cancels: kp sees
  // no error.
  EXPECT_NEAR(pid.integrator_V()[0], 0.1 / b + 0.3, 1e-6);
  // Without ki a P controller leaves the classic error load b / (1 + b kp).
  PidController p(pi_config(kp, 0.0), 1e6);
  FirstOrderPlant plant2{T, b};
  for (int k = 0; k < 3000; ++k) plant2.step(p.update(state_at(plant2.y), ref_at(0.1), kDt).voltage_V[0], -0.3);
  EXPECT_NEAR(plant2.y, (b * kp * 0.1 - b * 0.3) / (1.0 + b * kp), 1e-6);
}

TEST(PidController, SaturatesToSupplyAndFlags) {
  PidConfig c = pi_config(100.0, 0.0);
  PidController pid(c, 24.0);
  Reference ref;
  ref.q_rad = Vec3(1.0, -1.0, 0.1);
  const ControlOutput out = pid.update(JointState{}, ref, kDt);
  EXPECT_EQ(out.voltage_V[0], 24.0);
  EXPECT_EQ(out.voltage_V[1], -24.0);
  EXPECT_DOUBLE_EQ(out.voltage_V[2], 10.0);
  EXPECT_TRUE(out.saturated[0]);
  EXPECT_TRUE(out.saturated[1]);
  EXPECT_FALSE(out.saturated[2]);
  EXPECT_FALSE(out.non_finite);
}

// Windup scenario: the plant is blocked (y held at 0) for 5 s while the reference asks for
// far more than the supply can give; then released. A naive PI (output clamped, integrator
// not) is simulated alongside as the contrast.
TEST(PidController, AntiWindupBoundsIntegratorAndOvershootAfterRelease) {
  const double T = 0.2, b = 2.0, kp = 20.0, ki = 200.0, supply = 12.0, r = 1.0;
  PidConfig c = pi_config(kp, ki);
  c.integrator_limit_V = {10.0, 10.0, 10.0};
  c.anti_windup_gain_1_s = 20.0;
  PidController pid(c, supply);
  pid.reset(state_at(0.0));

  double naive_i = 0.0;
  auto naive_u = [&](double y) {
    const double e = r - y;
    const double u = std::clamp(kp * e + naive_i, -supply, supply);
    naive_i += kDt * ki * e;
    return u;
  };
  for (int k = 0; k < 5000; ++k) {
    const ControlOutput out = pid.update(state_at(0.0), ref_at(r), kDt);
    ASSERT_TRUE(out.saturated[0]);
    ASSERT_LE(std::abs(pid.integrator_V()[0]), c.integrator_limit_V[0]);
    naive_u(0.0);
  }
  // Back-calculation settles where ki e + kt (sat(u) - u) = 0, i.e. below the clamp here:
  // I = supply - kp e + ki e / kt.
  const double i_expected = std::min(c.integrator_limit_V[0], supply - kp * r + ki * r / c.anti_windup_gain_1_s);
  EXPECT_NEAR(pid.integrator_V()[0], i_expected, 1e-6);
  EXPECT_GT(naive_i, 900.0);  // what it would have been

  FirstOrderPlant ours{T, b}, naive{T, b};
  double ours_max = 0.0, naive_max = 0.0;
  for (int k = 0; k < 10000; ++k) {
    ours.step(pid.update(state_at(ours.y), ref_at(r), kDt).voltage_V[0]);
    naive.step(naive_u(naive.y));
    ours_max = std::max(ours_max, ours.y);
    naive_max = std::max(naive_max, naive.y);
  }
  // The plant's reach is b * supply = 24 > r, so after release both must converge; the
  // naive loop overshoots to its ceiling, ours only as much as the 10 V clamp allows:
  // at most r + b I_max / (1 + b kp) while the integrator unwinds.
  EXPECT_NEAR(ours.y, r, 1e-6);
  EXPECT_LE(ours_max, r + b * c.integrator_limit_V[0] / (1.0 + b * kp));
  EXPECT_GT(naive_max, 5.0 * ours_max - 4.0 * r);
  RecordProperty("overshoot_ours", std::to_string(ours_max - r));
  RecordProperty("overshoot_naive", std::to_string(naive_max - r));
}

TEST(PidController, DerivativeModesAndFeedforward) {
  PidConfig c = pi_config(10.0, 0.0);
  c.kd_V_s_rad = {2.0, 2.0, 2.0};
  c.kv_V_s_rad = {3.0, 3.0, 3.0};
  c.ka_V_s2_rad = {0.5, 0.5, 0.5};
  JointState s;
  s.q_rad.setConstant(0.1);
  s.qd_rad_s.setConstant(0.4);
  Reference ref;
  ref.q_rad.setConstant(0.2);
  ref.qd_rad_s.setConstant(1.0);
  ref.qdd_rad_s2.setConstant(2.0);
  {
    PidController pid(c, 24.0);
    const double u = pid.update(s, ref, kDt).voltage_V[0];
    EXPECT_NEAR(u, 10.0 * 0.1 + 2.0 * (1.0 - 0.4) + 3.0 * 1.0 + 0.5 * 2.0, 1e-12);
  }
  {
    c.derivative = PidConfig::Derivative::kOnMeasurement;
    PidController pid(c, 24.0);
    const double u = pid.update(s, ref, kDt).voltage_V[0];
    EXPECT_NEAR(u, 10.0 * 0.1 - 2.0 * 0.4 + 3.0 * 1.0 + 0.5 * 2.0, 1e-12);
  }
  {
    // A filtered D approaches its input as 1 - (tau / (tau + dt))^n.
    c.derivative = PidConfig::Derivative::kOnError;
    c.derivative_filter_Hz = 20.0;
    c.kp_V_rad = {0.0, 0.0, 0.0};
    c.kv_V_s_rad = {0.0, 0.0, 0.0};
    c.ka_V_s2_rad = {0.0, 0.0, 0.0};
    PidController pid(c, 24.0);
    pid.reset(JointState{});
    const double tau = 1.0 / (2.0 * std::numbers::pi * 20.0), a = tau / (tau + kDt);
    double u = 0.0;
    for (int n = 1; n <= 10; ++n) {
      u = pid.update(s, ref, kDt).voltage_V[0];
      EXPECT_NEAR(u, 2.0 * 0.6 * (1.0 - std::pow(a, n)), 1e-12);
    }
  }
}

TEST(PidController, NonFiniteInputGivesZeroAndFlagAndKeepsState) {
  PidController pid(pi_config(10.0, 100.0), 24.0);
  for (int k = 0; k < 10; ++k) pid.update(JointState{}, ref_at(0.1), kDt);
  const Vec3 integ = pid.integrator_V();
  JointState bad;
  bad.qd_rad_s[2] = std::numeric_limits<double>::quiet_NaN();
  ControlOutput out = pid.update(bad, ref_at(0.1), kDt);
  EXPECT_TRUE(out.non_finite);
  EXPECT_EQ(out.voltage_V, Vec3::Zero());
  Reference bad_ref = ref_at(0.1);
  bad_ref.qdd_rad_s2[0] = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(pid.update(JointState{}, bad_ref, kDt).non_finite);
  EXPECT_TRUE(pid.update(JointState{}, ref_at(0.1), std::numeric_limits<double>::quiet_NaN()).non_finite);
  EXPECT_EQ(pid.integrator_V(), integ);
  out = pid.update(JointState{}, ref_at(0.1), kDt);
  EXPECT_FALSE(out.non_finite);
  EXPECT_TRUE(out.voltage_V.allFinite());
}

}  // namespace
}  // namespace llrr::firmware
