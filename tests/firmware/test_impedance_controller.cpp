// ImpedanceController: guidance 0 is gravity + friction compensation only (gravity from the
// independent Newton-Euler); guidance 100 adds K dq + D dqd; the guidance ramp is
// rate-limited; non-finite input is refused.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "firmware/control/impedance_controller.h"
#include "sim/dynamics/newton_euler.h"

namespace llrr::firmware {
namespace {

constexpr double kDt = 1e-3;

double volts_for_torque(const sim::DriveParams& d, double tau) {
  return d.resistance_Ohm * tau / (d.gear_ratio * d.torque_constant_Nm_A);
}

TEST(Impedance, ZeroGuidanceIsGravityCompensationOnly) {
  const sim::RobotParams p;
  ImpedanceConfig cfg;
  cfg.guidance_percent = 0.0;
  ImpedanceController imp(cfg, 1e6, p);
  JointState s;
  s.q_rad = Vec3(0.3, -0.8, 1.7);
  Reference r;
  r.q_rad = s.q_rad + Vec3(0.3, -0.2, 0.4);  // far from the reference: no pull at 0 %
  r.qd_rad_s = Vec3(1.0, -1.0, 0.5);
  r.qdd_rad_s2 = Vec3(3.0, 2.0, -4.0);
  const ControlOutput out = imp.update(s, r, kDt);
  const Vec3 G = sim::generic::gravity(p, s.q_rad);
  for (int j = 0; j < 3; ++j) {
    EXPECT_NEAR(imp.torque_Nm()[j], G[j], 1e-9);  // at rest: exactly the weight
    EXPECT_NEAR(out.voltage_V[j], volts_for_torque(p.drives[static_cast<std::size_t>(j)], G[j]), 1e-9);
  }
}

TEST(Impedance, ZeroGuidanceMovingAddsOnlyFrictionAndBackEmf) {
  const sim::RobotParams p;
  ImpedanceConfig cfg;
  cfg.guidance_percent = 0.0;
  ImpedanceController imp(cfg, 1e6, p);
  JointState s;
  s.q_rad = Vec3(-0.2, -0.5, 1.4);
  s.qd_rad_s = Vec3(0.7, -0.03, 0.2);
  Reference r;
  r.q_rad = Vec3(1.0, 1.0, 1.0);
  const ControlOutput out = imp.update(s, r, kDt);
  const Vec3 G = sim::generic::gravity(p, s.q_rad);
  for (int j = 0; j < 3; ++j) {
    const auto& d = p.drives[static_cast<std::size_t>(j)];
    const double f = cfg.coulomb_compensation * d.coulomb_friction_Nm * std::tanh(s.qd_rad_s[j] / cfg.coulomb_smoothing_rad_s) +
                     cfg.viscous_compensation * d.viscous_friction_Nm_s * s.qd_rad_s[j];
    const double u = volts_for_torque(d, G[j] + f) + cfg.back_emf_compensation * d.back_emf_V_s * d.gear_ratio * s.qd_rad_s[j];
    EXPECT_NEAR(out.voltage_V[j], u, 1e-9);
  }
}

TEST(Impedance, FullGuidanceAddsStiffnessAndDamping) {
  const sim::RobotParams p;
  ImpedanceConfig cfg;
  cfg.guidance_percent = 100.0;
  cfg.inertia_feedforward = false;
  ImpedanceController imp(cfg, 1e6, p);
  JointState s;
  s.q_rad = Vec3(0.1, -0.4, 1.5);
  Reference r;
  r.q_rad = s.q_rad + Vec3(0.05, -0.1, 0.02);
  r.qd_rad_s = Vec3(0.2, 0.0, -0.1);  // joint at rest: D acts on qd_ref - 0
  imp.update(s, r, kDt);
  const Vec3 G = sim::generic::gravity(p, s.q_rad);
  for (int j = 0; j < 3; ++j) {
    const double k = cfg.stiffness_Nm_rad[static_cast<std::size_t>(j)], d = cfg.damping_Nm_s_rad[static_cast<std::size_t>(j)];
    EXPECT_NEAR(imp.torque_Nm()[j] - G[j], k * (r.q_rad[j] - s.q_rad[j]) + d * r.qd_rad_s[j], 1e-9);
  }
}

TEST(Impedance, GuidanceRampIsRateLimited) {
  const sim::RobotParams p;
  ImpedanceConfig cfg;
  cfg.guidance_percent = 0.0;
  cfg.guidance_rate_percent_s = 50.0;
  cfg.inertia_feedforward = false;
  ImpedanceController imp(cfg, 1e6, p);
  JointState s;
  s.q_rad = Vec3(0.0, -0.5, 1.57);
  Reference r;
  r.q_rad = s.q_rad + Vec3(0.1, 0.1, 0.1);
  const Vec3 G = sim::generic::gravity(p, s.q_rad);
  imp.set_guidance(100.0);
  EXPECT_DOUBLE_EQ(imp.guidance_target_percent(), 100.0);
  double prev = 0.0;
  for (int k = 1; k <= 2500; ++k) {
    imp.update(s, r, kDt);
    const double g = imp.guidance_percent();
    EXPECT_LE(g - prev, 50.0 * kDt + 1e-12);
    EXPECT_NEAR(g, std::min(100.0, 50.0 * k * kDt), 1e-9);
    // The stiffness felt follows the ramp.
    EXPECT_NEAR(imp.torque_Nm()[1] - G[1], g / 100.0 * cfg.stiffness_Nm_rad[1] * 0.1, 1e-9);
    prev = g;
  }
  EXPECT_DOUBLE_EQ(imp.guidance_percent(), 100.0);
  imp.set_guidance(150.0);  // clamped
  EXPECT_DOUBLE_EQ(imp.guidance_target_percent(), 100.0);
  imp.set_guidance(std::numeric_limits<double>::quiet_NaN());  // ignored
  EXPECT_DOUBLE_EQ(imp.guidance_target_percent(), 100.0);
  imp.set_guidance(-3.0);
  EXPECT_DOUBLE_EQ(imp.guidance_target_percent(), 0.0);
  imp.update(s, r, kDt);
  EXPECT_NEAR(imp.guidance_percent(), 100.0 - 50.0 * kDt, 1e-12);
  // reset() does not change the guidance level.
  imp.reset(s);
  EXPECT_NEAR(imp.guidance_percent(), 100.0 - 50.0 * kDt, 1e-12);
}

TEST(Impedance, SaturatesAndRejectsNonFinite) {
  const sim::RobotParams p;
  ImpedanceController imp(ImpedanceConfig{}, 24.0, p);
  JointState s;
  s.q_rad = Vec3(0.0, 0.0, 1.57);
  Reference r;
  r.q_rad = Vec3(1.0, 0.0, 1.57);  // 150 N m of pull at the hip
  ControlOutput out = imp.update(s, r, kDt);
  EXPECT_EQ(out.voltage_V[0], 24.0);
  EXPECT_TRUE(out.saturated[0]);
  EXPECT_FALSE(out.saturated[1]);
  r.q_rad[2] = std::numeric_limits<double>::infinity();
  out = imp.update(s, r, kDt);
  EXPECT_TRUE(out.non_finite);
  EXPECT_EQ(out.voltage_V, Vec3::Zero());
}

}  // namespace
}  // namespace llrr::firmware
