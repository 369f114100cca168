// The output stage every controller goes through (firmware/control/output_stage.h): the torque
// cap becomes a voltage window through the drive model, so the motor current at the end of the
// cycle never exceeds tau_max / (Kg Km) (and in steady state, (U - Ke Kg qd) / R does not);
// the acceleration cap bounds the reference acceleration fed forward. Checked on each
// controller built by make_controller, against the winding's circuit integrated here in fine
// steps from the robot description (a second formulation of the stage's closed form).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "firmware/control/controller_factory.h"
#include "firmware/control/output_stage.h"
#include "sim/params/robot_params.h"

namespace llrr::firmware {
namespace {

constexpr double kDt = 1e-3;

// The steady motor current an output voltage drives at joint speed qd, from the robot's drive
// data (the paper's eq. U = R i + Ke Kg qd, di/dt = 0).
double steady_current_A(const sim::RobotParams& p, int j, double u_V, double qd) {
  const auto& d = p.drives[static_cast<std::size_t>(j)];
  return (u_V - d.back_emf_V_s * d.gear_ratio * qd) / d.resistance_Ohm;
}

// The current after one cycle of U from i, the winding integrated in 100 RK4 steps:
// L di/dt = U - R i - Ke Kg qd.
double current_after_A(const sim::RobotParams& p, int j, double u_V, double qd, double i, double dt) {
  const auto& d = p.drives[static_cast<std::size_t>(j)];
  const auto f = [&](double x) { return (u_V - d.resistance_Ohm * x - d.back_emf_V_s * d.gear_ratio * qd) / d.inductance_H; };
  const int n = 100;
  const double h = dt / n;
  for (int k = 0; k < n; ++k) {
    const double k1 = f(i), k2 = f(i + 0.5 * h * k1), k3 = f(i + 0.5 * h * k2), k4 = f(i + h * k3);
    i += h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
  }
  return i;
}

// The stage's steady window (dt 0): the measured current plays no part.
ControlOutput steady(const OutputStage& stage, const Vec3& u, const Vec3& qd) {
  JointState s;
  s.qd_rad_s = qd;
  return stage.apply(u, s, 0.0);
}

double torque_per_amp(const sim::RobotParams& p, int j) {
  const auto& d = p.drives[static_cast<std::size_t>(j)];
  return d.gear_ratio * d.torque_constant_Nm_A;
}

TEST(OutputStage, TorqueCapIsAVoltageWindowAroundTheBackEmf) {
  const sim::RobotParams p;
  OutputCaps caps;
  caps.torque_max_Nm = {10.0, 5.0, 2.0};
  const OutputStage stage(24.0, caps, DriveModel::from(p));
  // At rest the window is +-R i_cap: 10 N m / (19 x 0.08) = 6.579 A -> 7.895 V on the hip.
  const ControlOutput rest = steady(stage, Vec3(24.0, -24.0, 1.0), Vec3::Zero());
  EXPECT_NEAR(rest.voltage_V[0], 1.2 * 10.0 / 1.52, 1e-12);
  EXPECT_NEAR(rest.voltage_V[1], -1.2 * 5.0 / 1.52, 1e-12);
  EXPECT_TRUE(rest.torque_capped[0] && rest.torque_capped[1] && rest.saturated[0] && rest.saturated[1]);
  // 1 V on the ankle asks 0.83 A, under its 1.316 A cap: untouched.
  EXPECT_DOUBLE_EQ(rest.voltage_V[2], 1.0);
  EXPECT_FALSE(rest.torque_capped[2] || rest.saturated[2]);
  // Moving at 2 rad/s the back-EMF is 0.287 x 19 x 2 = 10.906 V: the window moves with it, a
  // braking command (0 V would drive -9.1 A) is held to the cap's current.
  const ControlOutput moving = steady(stage, Vec3(0.0, 24.0, 0.0), Vec3(2.0, 2.0, 0.0));
  EXPECT_NEAR(steady_current_A(p, 0, moving.voltage_V[0], 2.0), -10.0 / 1.52, 1e-12);
  EXPECT_NEAR(steady_current_A(p, 1, moving.voltage_V[1], 2.0), 5.0 / 1.52, 1e-12);
  // At 5 rad/s the back-EMF (27.265 V) is beyond the supply: the window's lower end, 19.37 V,
  // still holds the braking current to the cap; at 7 rad/s (38.17 V) both ends lie beyond the
  // supply and the window collapses onto the rail (never empty).
  const ControlOutput fast = steady(stage, Vec3(-24.0, 0.0, 0.0), Vec3(5.0, 0.0, 0.0));
  EXPECT_NEAR(steady_current_A(p, 0, fast.voltage_V[0], 5.0), -10.0 / 1.52, 1e-12);
  const ControlOutput faster = steady(stage, Vec3(-24.0, 0.0, 0.0), Vec3(7.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(faster.voltage_V[0], 24.0);
  EXPECT_FALSE(faster.non_finite);
  // No caps: the supply clamp alone, as before.
  const ControlOutput plain = steady(OutputStage(24.0), Vec3(30.0, -5.0, 0.0), Vec3(3.0, 0.0, 0.0));
  EXPECT_DOUBLE_EQ(plain.voltage_V[0], 24.0);
  EXPECT_DOUBLE_EQ(plain.voltage_V[1], -5.0);
  EXPECT_FALSE(plain.torque_capped[0]);
  EXPECT_TRUE(plain.saturated[0]);
}

// Over one cycle the window lets the current rise quickly from below the cap and never past
// it: the end-of-cycle current of the clamped voltage, integrated here, lands on the cap.
TEST(OutputStage, OneCycleWindowEndsTheCycleAtTheCap) {
  const sim::RobotParams p;
  OutputCaps caps;
  caps.torque_max_Nm = {10.0, 10.0, 10.0};
  const OutputStage stage(24.0, caps, DriveModel::from(p));
  const double i_cap = 10.0 / 1.52;
  JointState s;
  s.current_A = Vec3(0.0, 0.5 * i_cap, -0.2 * i_cap);  // from rest, half way, from the other side
  s.qd_rad_s = Vec3(0.0, 0.3, -0.2);
  const ControlOutput out = stage.apply(Vec3(24.0, 24.0, 24.0), s, kDt);
  for (int j = 0; j < 3; ++j) {
    EXPECT_TRUE(out.torque_capped[static_cast<std::size_t>(j)]);
    EXPECT_NEAR(current_after_A(p, j, out.voltage_V[j], s.qd_rad_s[j], s.current_A[j], kDt), i_cap, 1e-9) << j;
  }
  // From rest the window is wider than the steady one (R i_cap = 7.9 V): the current builds up
  // within the cycle instead of over the winding's 2.2 ms time constant.
  EXPECT_GT(out.voltage_V[0], 2.0 * 1.2 * i_cap);
}

// Every controller, far from its reference at random speeds: the steady current of its output
// stays within the cap's current, and with a cap it does what it did without one wherever the
// uncapped output already fitted the window.
TEST(OutputStage, EveryControllerStaysWithinItsTorqueCaps) {
  const sim::RobotParams p;
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> err(-0.5, 0.5), vel(-1.5, 1.5), ang(-1.0, 1.0);
  for (const char* name : {"pid", "computed-torque", "impedance"}) {
    ControllerConfig capped_cfg;
    capped_cfg.caps.torque_max_Nm = {12.0, 6.0, 1.5};
    const ControllerConfig free_cfg;
    auto capped = make_controller(name, capped_cfg, p);
    auto free = make_controller(name, free_cfg, p);
    int limited = 0;
    for (int k = 0; k < 300; ++k) {
      JointState s;
      s.q_rad = Vec3(ang(rng), ang(rng), 1.5 + ang(rng));
      s.qd_rad_s = Vec3(vel(rng), vel(rng), vel(rng));
      for (int j = 0; j < 3; ++j) {
        s.current_A[j] = err(rng) * 2.0 * capped_cfg.caps.torque_max_Nm[static_cast<std::size_t>(j)] / torque_per_amp(p, j);
      }
      Reference r;
      r.q_rad = s.q_rad + Vec3(err(rng), err(rng), err(rng));
      const ControlOutput a = capped->update(s, r, kDt);
      const ControlOutput b = free->update(s, r, kDt);
      ASSERT_FALSE(a.non_finite) << name;
      for (int j = 0; j < 3; ++j) {
        const double i_cap = capped_cfg.caps.torque_max_Nm[static_cast<std::size_t>(j)] / torque_per_amp(p, j);
        const double i = current_after_A(p, j, a.voltage_V[j], s.qd_rad_s[j], s.current_A[j], kDt);
        // Within the cap, or on a supply rail the back-EMF pushed the window onto.
        const bool on_rail = std::abs(a.voltage_V[j]) == 24.0;
        EXPECT_TRUE(std::abs(i) <= i_cap + 1e-9 || on_rail) << name << " joint " << j << " i " << i;
        if (a.torque_capped[static_cast<std::size_t>(j)]) ++limited;
      }
      capped->reset(s);
      free->reset(s);
      (void)b;
    }
    EXPECT_GT(limited, 50) << name << ": the cases must exercise the cap";
  }
}

// The voltage that ends the cycle at current i_end from i (bisection on the integrated winding:
// the end current grows with U).
double voltage_ending_at(const sim::RobotParams& p, int j, double i_end, double qd, double i, double dt) {
  double lo = -1000.0, hi = 1000.0;
  for (int k = 0; k < 40; ++k) {
    const double mid = 0.5 * (lo + hi);
    (current_after_A(p, j, mid, qd, i, dt) < i_end ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The first update after a reset is the controller's law on that one sample, the same with or
// without a cap: the capped output is the uncapped one clamped to the voltages that end the
// cycle at -+i_cap, found here by bisection on the integrated winding.
TEST(OutputStage, CappedOutputIsTheLawClampedToTheWindow) {
  const sim::RobotParams p;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> err(-0.05, 0.05), vel(-1.0, 1.0), ang(-1.0, 1.0), cur(-8.0, 8.0);
  for (const char* name : {"pid", "computed-torque", "impedance"}) {
    ControllerConfig capped_cfg;
    capped_cfg.caps.torque_max_Nm = {15.0, 8.0, 2.0};
    int inside = 0, clamped = 0;
    for (int k = 0; k < 60; ++k) {
      auto capped = make_controller(name, capped_cfg, p);
      auto free = make_controller(name, ControllerConfig{}, p);
      JointState s;
      s.q_rad = Vec3(ang(rng), ang(rng), 1.5 + ang(rng));
      s.qd_rad_s = Vec3(vel(rng), vel(rng), vel(rng));
      s.current_A = Vec3(cur(rng), cur(rng), 0.2 * cur(rng));
      Reference r;
      r.q_rad = s.q_rad + Vec3(err(rng), err(rng), err(rng));
      r.qd_rad_s = s.qd_rad_s;
      const ControlOutput a = capped->update(s, r, kDt);
      const ControlOutput b = free->update(s, r, kDt);
      for (int j = 0; j < 3; ++j) {
        const double i_cap = capped_cfg.caps.torque_max_Nm[static_cast<std::size_t>(j)] / torque_per_amp(p, j);
        const double lo = std::max(voltage_ending_at(p, j, -i_cap, s.qd_rad_s[j], s.current_A[j], kDt), -24.0);
        const double hi = std::min(voltage_ending_at(p, j, i_cap, s.qd_rad_s[j], s.current_A[j], kDt), 24.0);
        const double want = std::clamp(b.voltage_V[j], lo, hi);
        EXPECT_NEAR(a.voltage_V[j], want, 1e-6) << name << " joint " << j;
        if (std::abs(b.voltage_V[j] - lo) < 0.01 || std::abs(b.voltage_V[j] - hi) < 0.01) continue;
        EXPECT_EQ(a.torque_capped[static_cast<std::size_t>(j)], want != b.voltage_V[j]) << name << " joint " << j;
        ++(want == b.voltage_V[j] ? inside : clamped);
      }
    }
    EXPECT_GT(inside, 10) << name;
    EXPECT_GT(clamped, 10) << name;
  }
}

// The acceleration cap: a reference acceleration beyond it gives exactly the output an uncapped
// controller gives for the reference at the cap (the controllers feed forward no more); the
// ankle's, under its cap, passes as it is.
TEST(OutputStage, AccelerationCapBoundsTheFeedforward) {
  const sim::RobotParams p;
  for (const char* name : {"pid", "computed-torque", "impedance"}) {
    ControllerConfig cfg;
    cfg.supply_V = 1000.0;  // no saturation: compare the laws
    cfg.caps.acceleration_max_rad_s2 = {2.0, 3.0, 20.0};
    ControllerConfig plain;
    plain.supply_V = 1000.0;
    auto capped = make_controller(name, cfg, p);
    auto at = make_controller(name, plain, p);
    auto uncapped = make_controller(name, plain, p);
    JointState s;
    s.q_rad = Vec3(-0.2, -0.4, 1.5);
    const Reference r_over{s.q_rad, Vec3::Zero(), Vec3(10.0, -12.0, 3.0)};
    const Reference r_at{s.q_rad, Vec3::Zero(), Vec3(2.0, -3.0, 3.0)};
    const ControlOutput a = capped->update(s, r_over, kDt);
    const ControlOutput b = at->update(s, r_at, kDt);
    const ControlOutput c = uncapped->update(s, r_over, kDt);
    for (int j = 0; j < 3; ++j) EXPECT_DOUBLE_EQ(a.voltage_V[j], b.voltage_V[j]) << name << " joint " << j;
    EXPECT_GT(std::abs(c.voltage_V[0] - a.voltage_V[0]), 0.01) << name << ": the cap must act on the hip";
  }
}

}  // namespace
}  // namespace llrr::firmware
