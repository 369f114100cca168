// ComputedTorqueController: the torque at zero tracking error is the inverse dynamics,
// computed here independently by the generic Newton-Euler (sim/dynamics/newton_euler.h),
// plus the drive's rotor inertia and friction; the voltage is the motor model's inverse.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "firmware/control/computed_torque_controller.h"
#include "sim/dynamics/newton_euler.h"

namespace llrr::firmware {
namespace {

constexpr double kDt = 1e-3;

struct Case {
  Vec3 q, qd, qdd;
};

std::vector<Case> random_cases(int n) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ang(-2.0, 2.0), vel(-1.5, 1.5), acc(-5.0, 5.0);
  std::vector<Case> out;
  for (int i = 0; i < n; ++i) {
    out.push_back({Vec3(ang(rng), ang(rng), ang(rng)), Vec3(vel(rng), vel(rng), vel(rng)),
                   Vec3(acc(rng), acc(rng), acc(rng))});
  }
  return out;
}

Vec3 expected_torque(const sim::RobotParams& p, const Case& c, const ComputedTorqueConfig& cfg) {
  const Eigen::Vector3d g(p.gravity_m_s2[0], p.gravity_m_s2[1], 0.0);
  Vec3 tau = sim::generic::inverse_dynamics(p, g, c.q, c.qd, c.qdd);
  for (int j = 0; j < 3; ++j) {
    const auto& d = p.drives[static_cast<std::size_t>(j)];
    if (cfg.rotor_inertia) tau[j] += d.gear_ratio * d.gear_ratio * d.rotor_inertia_kg_m2 * c.qdd[j];
    tau[j] += cfg.friction_compensation * (d.coulomb_friction_Nm * std::tanh(c.qd[j] / cfg.coulomb_smoothing_rad_s) +
                                           d.viscous_friction_Nm_s * c.qd[j]);
  }
  return tau;
}

TEST(ComputedTorque, ZeroErrorTorqueIsInverseDynamicsPlusDrive) {
  const sim::RobotParams p;
  for (const bool rotor : {true, false}) {
    for (const double fric : {0.0, 1.0}) {
      ComputedTorqueConfig cfg;
      cfg.rotor_inertia = rotor;
      cfg.friction_compensation = fric;
      cfg.current_loop = false;  // the pure motor-model inverse; the loop is tested below
      ComputedTorqueController ct(cfg, 1e6, p);  // no saturation: compare raw voltages
      for (const Case& c : random_cases(50)) {
        JointState s;
        s.q_rad = c.q;
        s.qd_rad_s = c.qd;
        Reference r{c.q, c.qd, c.qdd};
        ct.reset(s);
        const ControlOutput out = ct.update(s, r, kDt);
        const Vec3 tau = expected_torque(p, c, cfg);
        for (int j = 0; j < 3; ++j) {
          const auto& d = p.drives[static_cast<std::size_t>(j)];
          EXPECT_NEAR(ct.torque_Nm()[j], tau[j], 1e-9 * (1.0 + std::abs(tau[j])));
          // Motor model: U = R tau / (Kg Km) + Ke Kg qd.
          const double u = d.resistance_Ohm * tau[j] / (d.gear_ratio * d.torque_constant_Nm_A) +
                           d.back_emf_V_s * d.gear_ratio * c.qd[j];
          EXPECT_NEAR(out.voltage_V[j], u, 1e-9 * (1.0 + std::abs(u)));
        }
      }
    }
  }
}

TEST(ComputedTorque, PdActsThroughTheInertiaMatrix) {
  // With an error the extra torque is Mbar (kp e + kd e'); isolate it by differencing with
  // the zero-error torque at the same state.
  const sim::RobotParams p;
  ComputedTorqueConfig cfg;
  ComputedTorqueController ct(cfg, 1e6, p);
  const Case c = random_cases(1)[0];
  JointState s;
  s.q_rad = c.q;
  s.qd_rad_s = c.qd;
  Reference r{c.q, c.qd, c.qdd};
  ct.update(s, r, kDt);
  const Vec3 tau0 = ct.torque_Nm();
  const Vec3 e(0.01, -0.02, 0.005), ed(0.1, 0.0, -0.2);
  r.q_rad += e;
  r.qd_rad_s += ed;
  ct.update(s, r, kDt);
  Mat3 M = sim::generic::mass_matrix(p, c.q);
  for (int j = 0; j < 3; ++j) {
    const auto& d = p.drives[static_cast<std::size_t>(j)];
    M(j, j) += d.gear_ratio * d.gear_ratio * d.rotor_inertia_kg_m2;
  }
  Vec3 fric_delta;  // Coulomb uses qd_ref, which changed with ed
  for (int j = 0; j < 3; ++j) {
    const double fc = p.drives[static_cast<std::size_t>(j)].coulomb_friction_Nm, eps = cfg.coulomb_smoothing_rad_s;
    fric_delta[j] = fc * (std::tanh((c.qd[j] + ed[j]) / eps) - std::tanh(c.qd[j] / eps));
  }
  const Vec3 expected = M * (Vec3(cfg.kp_1_s2[0], cfg.kp_1_s2[1], cfg.kp_1_s2[2]).cwiseProduct(e) +
                             Vec3(cfg.kd_1_s[0], cfg.kd_1_s[1], cfg.kd_1_s[2]).cwiseProduct(ed)) +
                         fric_delta;
  for (int j = 0; j < 3; ++j) EXPECT_NEAR(ct.torque_Nm()[j] - tau0[j], expected[j], 1e-9);
}

// The current loop adds kp (i_des - i) + ki sum(i_des - i) dt (clamped) to the feedforward.
TEST(ComputedTorque, CurrentLoopAddsPiOnCurrentError) {
  const sim::RobotParams p;
  ComputedTorqueConfig on;
  on.current_loop = true;
  ComputedTorqueConfig off = on;
  off.current_loop = false;
  ComputedTorqueController a(on, 1e6, p), b(off, 1e6, p);
  const Case c = random_cases(1)[0];
  JointState s;
  s.q_rad = c.q;
  s.qd_rad_s = c.qd;
  s.current_A = Vec3(0.5, -1.0, 0.2);
  const Reference r{c.q, c.qd, c.qdd};
  double integral[3] = {0, 0, 0};
  for (int k = 0; k < 20; ++k) {  // long enough to reach the clamp
    const Vec3 ua = a.update(s, r, kDt).voltage_V, ub = b.update(s, r, kDt).voltage_V;
    for (int j = 0; j < 3; ++j) {
      const auto J = static_cast<std::size_t>(j);
      const double err = b.current_des_A()[j] - s.current_A[j];
      EXPECT_NEAR(ua[j] - ub[j], on.current_kp_V_A[J] * err + integral[j], 1e-9) << "k " << k << " j " << j << " err " << err;
      const double lim = on.current_integrator_limit_V[J];
      integral[j] = std::clamp(integral[j] + kDt * on.current_ki_V_A_s[J] * err, -lim, lim);
    }
  }
}

TEST(ComputedTorque, SaturatesAndRejectsNonFinite) {
  const sim::RobotParams p;
  ComputedTorqueController ct(ComputedTorqueConfig{}, 24.0, p);
  Reference r;
  r.q_rad = Vec3(0.0, -1.0, 0.0);  // a huge knee error (M couples it into every joint)
  ControlOutput out = ct.update(JointState{}, r, kDt);
  EXPECT_EQ(out.voltage_V[1], -24.0);
  EXPECT_TRUE(out.saturated[1]);
  for (int j = 0; j < 3; ++j) {
    EXPECT_LE(std::abs(out.voltage_V[j]), 24.0);
    EXPECT_EQ(out.saturated[static_cast<std::size_t>(j)], std::abs(out.voltage_V[j]) == 24.0);
  }
  JointState bad;
  bad.q_rad[1] = std::numeric_limits<double>::quiet_NaN();
  out = ct.update(bad, r, kDt);
  EXPECT_TRUE(out.non_finite);
  EXPECT_EQ(out.voltage_V, Vec3::Zero());
}

TEST(ComputedTorque, IntegratorFreezesWhileSaturatedDeeper) {
  const sim::RobotParams p;
  ComputedTorqueConfig cfg;
  cfg.ki_1_s3 = {100.0, 100.0, 100.0};
  cfg.integrator_limit_rad_s2 = {50.0, 50.0, 50.0};
  ComputedTorqueController ct(cfg, 24.0, p);
  Reference r;
  r.q_rad = Vec3(1.0, 0.0, 0.0);
  JointState s;
  // Saturated at the hip for 2 s: conditional integration must keep the hip integral at 0,
  // while the knee (unsaturated, zero error) stays at 0 too.
  for (int k = 0; k < 2000; ++k) {
    const ControlOutput out = ct.update(s, r, kDt);
    ASSERT_TRUE(out.saturated[0]);
  }
  // Release the hip error: the first unsaturated output must equal the integral-free law.
  ComputedTorqueConfig cfg0 = cfg;
  cfg0.ki_1_s3 = {0.0, 0.0, 0.0};
  ComputedTorqueController ref_ct(cfg0, 24.0, p);
  r.q_rad = Vec3(-0.003, 0.0, 0.0);  // 19 N m: inside the supply
  const ControlOutput a = ct.update(s, r, kDt), b = ref_ct.update(s, r, kDt);
  EXPECT_NEAR(a.voltage_V[0], b.voltage_V[0], 1e-12);
}

}  // namespace
}  // namespace llrr::firmware
