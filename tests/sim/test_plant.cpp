// The assembled plant: energy, the drives' analytic steady states, stiction, determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <Eigen/LU>
#include <cstring>
#include <numbers>

#include "random_states.h"
#include "sim/drive/dc_drive.h"
#include "sim/dynamics/newton_euler.h"
#include "sim/plant/plant.h"

namespace llrr::sim {
namespace {

using testing::Random;
constexpr double kPi = std::numbers::pi;

PlantOptions passive_options() {
  PlantOptions o;
  o.links = true;
  o.gravity = true;
  o.rotor_inertia = false;
  o.friction = false;
  o.motors = false;
  return o;
}

PlantOptions bare_drive_options() {
  PlantOptions o;
  o.links = false;
  return o;
}

TEST(Plant, PassiveChainConservesEnergy) {
  Plant plant(RobotParams{}, passive_options());
  plant.reset(PlantState{Vec3(0.3, -0.2, 0.1), Vec3::Zero(), Vec3::Zero()});
  const double e0 = plant.mechanical_energy_J();
  double worst = 0.0, max_speed = 0.0;
  while (plant.time_s() < 5.0 - 1e-9) {
    plant.step();
    worst = std::max(worst, std::fabs(plant.mechanical_energy_J() - e0));
    max_speed = std::max(max_speed, plant.state().qd_rad_s.cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst / std::fabs(e0), 1e-6) << "E0 = " << e0 << " J";
  // It really swung (energy trivially conserved at rest would prove nothing).
  EXPECT_GT(max_speed, 3.0);
}

TEST(Plant, ForwardDynamicsInvertsNewtonEuler) {
  Random rnd(21);
  PlantOptions o;
  o.friction = false;
  const RobotParams p;
  Plant plant(p, o);
  for (int k = 0; k < 200; ++k) {
    const PlantState x{rnd.vec(-3.0, 3.0), rnd.vec(-5.0, 5.0), rnd.vec(-10.0, 10.0)};
    const Vec3 u = rnd.vec(-24.0, 24.0), tau_ext = rnd.vec(-5.0, 5.0);
    plant.set_voltage(u);
    plant.set_external_torque(tau_ext);
    PlantState dx;
    plant.derivative(x, dx);
    const Eigen::Vector3d g(p.gravity_m_s2[0], p.gravity_m_s2[1], 0.0);
    Vec3 lhs = generic::inverse_dynamics(p, g, x.q_rad, x.qd_rad_s, dx.qd_rad_s);
    Vec3 rhs = tau_ext;
    for (Eigen::Index j = 0; j < 3; ++j) {
      const DriveParams& d = p.drives[static_cast<std::size_t>(j)];
      lhs[j] += d.gear_ratio * d.gear_ratio * d.rotor_inertia_kg_m2 * dx.qd_rad_s[j];
      rhs[j] += d.gear_ratio * d.torque_constant_Nm_A * x.i_A[j];
      const double di = (u[j] - d.resistance_Ohm * x.i_A[j] - d.back_emf_V_s * d.gear_ratio * x.qd_rad_s[j]) /
                        d.inductance_H;
      EXPECT_NEAR(dx.i_A[j], di, 1e-9 * std::max(1.0, std::fabs(di)));
    }
    EXPECT_LT((lhs - rhs).cwiseAbs().maxCoeff(), 1e-9);
    EXPECT_EQ(dx.q_rad, x.qd_rad_s);
  }
}

// Three bare drives at 10, 5 and 3 V at once reach the analytic steady speed
// qd = (Kg Km U / R - Fc) / (b + Kg^2 Km Ke / R), and the current U/R - Ke Kg qd / R.
TEST(Plant, BareDrivesReachAnalyticSteadySpeed) {
  const RobotParams p;
  Plant plant(p, bare_drive_options());
  plant.reset(PlantState{});
  const Vec3 u(10.0, 5.0, 3.0);
  plant.set_voltage(u);
  plant.advance_to(1.0);  // the slowest time constant is a few ms
  for (Eigen::Index j = 0; j < 3; ++j) {
    const DriveParams& d = p.drives[static_cast<std::size_t>(j)];
    const double Kg = d.gear_ratio, Km = d.torque_constant_Nm_A, Ke = d.back_emf_V_s, R = d.resistance_Ohm;
    const double expected = (Kg * Km * u[j] / R - d.coulomb_friction_Nm) /
                            (d.viscous_friction_Nm_s + Kg * Kg * Km * Ke / R);
    EXPECT_NEAR(expected, bare_drive_steady_speed_rad_s(d, u[j]), 1e-15);
    const double qd = plant.state().qd_rad_s[j];
    EXPECT_LT(std::fabs(qd - expected) / expected, 0.005) << "U = " << u[j] << " V, qd = " << qd;
    EXPECT_NEAR(plant.state().i_A[j], (u[j] - Ke * Kg * qd) / R, 1e-9);
  }
  EXPECT_NEAR(plant.state().qd_rad_s[0], 1.4638, 1e-4);  // the figure quoted in sim/README.md
}

TEST(Plant, BareDriveBelowStallTorqueDoesNotMove) {
  const RobotParams p;
  const DriveParams& d = p.drives[0];
  // Stall torque Kg Km U / R = Fs at U = Fs R / (Kg Km) = 0.7105 V.
  const double u_break = d.static_friction_Nm * d.resistance_Ohm / (d.gear_ratio * d.torque_constant_Nm_A);
  ASSERT_NEAR(u_break, 0.7105, 1e-4);
  Plant plant(p, bare_drive_options());
  plant.reset(PlantState{});
  plant.set_voltage(Vec3::Constant(0.98 * u_break));
  plant.advance_to(1.0);
  EXPECT_EQ(plant.state().q_rad, Vec3::Zero());
  EXPECT_EQ(plant.state().qd_rad_s, Vec3::Zero());
  EXPECT_EQ(plant.held_mask(), 0b111);
  // Stalled: the full U/R flows and friction holds Kg Km U/R.
  EXPECT_NEAR(plant.state().i_A[0], 0.98 * u_break / d.resistance_Ohm, 1e-9);
  EXPECT_NEAR(plant.friction_torque_Nm(plant.state())[0], -0.98 * d.static_friction_Nm, 1e-9);
}

TEST(Plant, BareDriveSlightlyAboveStallTorqueBreaksAway) {
  const RobotParams p;
  const DriveParams& d = p.drives[0];
  const double u_break = d.static_friction_Nm * d.resistance_Ohm / (d.gear_ratio * d.torque_constant_Nm_A);
  Plant plant(p, bare_drive_options());
  plant.reset(PlantState{});
  const double u = 1.03 * u_break;
  plant.set_voltage(Vec3(u, -u, u));
  plant.advance_to(2.0);
  const double expected = bare_drive_steady_speed_rad_s(d, u);  // 0.0157 rad/s, outside the band
  ASSERT_GT(expected, p.stiction_velocity_band_rad_s);
  EXPECT_EQ(plant.held_mask(), 0);
  EXPECT_NEAR(plant.state().qd_rad_s[0], expected, 0.005 * expected);
  EXPECT_NEAR(plant.state().qd_rad_s[1], -expected, 0.005 * expected);
  EXPECT_GT(plant.state().q_rad[0], 0.02);
  EXPECT_LT(plant.state().q_rad[1], -0.02);
}

TEST(Plant, HangingLegWithShortedMotorsStaysAtRest) {
  Plant plant(RobotParams{}, PlantOptions{});
  const Vec3 q0(-kPi / 2.0, 0.0, 0.0);
  plant.reset(PlantState{q0, Vec3::Zero(), Vec3::Zero()});
  plant.set_voltage(Vec3::Zero());
  plant.advance_to(5.0);
  EXPECT_LT((plant.state().q_rad - q0).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT(plant.state().qd_rad_s.cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(plant.held_mask(), 0b111);
}

struct OffVertical {
  Vec3 q0;
  Eigen::Index joint;  // the joint whose gravity torque is probed
  bool moves;
};

class PlantOffVertical : public ::testing::TestWithParam<OffVertical> {};

TEST_P(PlantOffVertical, StaysBelowFsMovesAbove) {
  const RobotParams p;
  const OffVertical c = GetParam();
  const double fs = p.drives[0].static_friction_Nm;
  // Static precondition, from the model's own gravity torques.
  const Vec3 G = RigidModel(p).gravity(c.q0);
  if (c.moves) {
    ASSERT_GT(std::fabs(G[c.joint]), 1.5 * fs);
  } else {
    ASSERT_LT(G.cwiseAbs().maxCoeff(), 0.8 * fs);
  }
  Plant plant(p, PlantOptions{});
  plant.reset(PlantState{c.q0, Vec3::Zero(), Vec3::Zero()});
  plant.advance_to(2.0);
  const Vec3 dq = plant.state().q_rad - c.q0;
  if (c.moves) {
    // It falls toward the hanging position: against the sign of its gravity torque.
    EXPECT_LT(dq[c.joint] * G[c.joint], 0.0);
    EXPECT_GT(std::fabs(dq[c.joint]), 0.02);
  } else {
    EXPECT_EQ(dq, Vec3::Zero());
    EXPECT_EQ(plant.held_mask(), 0b111);
  }
}

INSTANTIATE_TEST_SUITE_P(
    GravityTorqueVsFs, PlantOffVertical,
    ::testing::Values(OffVertical{Vec3(-kPi / 2.0 + 0.02, 0.0, 0.0), 0, false},   // hip 0.57 N m
                      OffVertical{Vec3(-kPi / 2.0 + 0.10, 0.0, 0.0), 0, true},    // hip 2.8 N m
                      OffVertical{Vec3(-kPi / 2.0, 0.06, 0.0), 1, false},         // knee 0.53 N m
                      OffVertical{Vec3(-kPi / 2.0, -0.25, 0.0), 1, true}));       // knee 2.2 N m (hip too)

// Energy bookkeeping with the motors on. Mechanical: dE/dt = Kg Km i qd - b qd^2 + tau_ext qd
// (Coulomb and static friction set to 0 to keep the integrand smooth). Electrical:
// U i = R i^2 + d(L i^2 / 2)/dt + Ke Kg qd i. With Ke != Km the power the back-EMF takes
// from the circuit, Ke Kg qd i, is not the power the motor gives the joint, Km Kg qd i.
TEST(Plant, EnergyBalanceWithMotorsAccountsForKeNotEqualKm) {
  RobotParams p;
  for (auto& d : p.drives) d.static_friction_Nm = d.coulomb_friction_Nm = 0.0;
  Plant plant(p, PlantOptions{});
  plant.reset(PlantState{Vec3(-1.2, 0.4, 0.1), Vec3::Zero(), Vec3::Zero()});
  auto inputs = [](double t) {
    return Vec3(8.0 * std::sin(3.0 * t), -5.0 * std::sin(2.0 * t + 0.5), 3.0 * std::sin(5.0 * t));
  };
  const Vec3 tau_ext(0.5, -0.3, 0.05);
  plant.set_external_torque(tau_ext);
  const double e0 = plant.mechanical_energy_J();
  double w_motor = 0.0, w_visc = 0.0, w_ext = 0.0, w_elec = 0.0, w_ohm = 0.0, w_emf = 0.0;
  auto powers = [&](const PlantState& x, const Vec3& u, std::array<double, 6>& pw) {
    pw.fill(0.0);
    for (Eigen::Index j = 0; j < 3; ++j) {
      const DriveParams& d = p.drives[static_cast<std::size_t>(j)];
      const double qd = x.qd_rad_s[j], i = x.i_A[j];
      pw[0] += d.gear_ratio * d.torque_constant_Nm_A * i * qd;
      pw[1] += d.viscous_friction_Nm_s * qd * qd;
      pw[2] += tau_ext[j] * qd;
      pw[3] += u[j] * i;
      pw[4] += d.resistance_Ohm * i * i;
      pw[5] += d.back_emf_V_s * d.gear_ratio * qd * i;
    }
  };
  // Trapezoidal quadrature of the powers at the step boundaries, with the voltage held
  // constant over each step (as the plant sees it).
  std::array<double, 6> pa{}, pb{};
  const double dt = plant.options().dt_s;
  while (plant.time_s() < 3.0 - 1e-9) {
    const Vec3 u = inputs(plant.time_s());
    plant.set_voltage(u);
    powers(plant.state(), u, pa);
    plant.step();
    powers(plant.state(), u, pb);
    w_motor += 0.5 * dt * (pa[0] + pb[0]);
    w_visc += 0.5 * dt * (pa[1] + pb[1]);
    w_ext += 0.5 * dt * (pa[2] + pb[2]);
    w_elec += 0.5 * dt * (pa[3] + pb[3]);
    w_ohm += 0.5 * dt * (pa[4] + pb[4]);
    w_emf += 0.5 * dt * (pa[5] + pb[5]);
  }
  const double de_mech = plant.mechanical_energy_J() - e0;
  double e_mag = 0.0;
  for (Eigen::Index j = 0; j < 3; ++j) {
    e_mag += 0.5 * p.drives[static_cast<std::size_t>(j)].inductance_H * plant.state().i_A[j] * plant.state().i_A[j];
  }
  const double scale = w_motor > 0 ? std::fabs(w_motor) + w_visc : 1.0;
  // Trapezoid error ~ T dt^2 / 12 max|P''|: well under 1e-5 of the work moved here.
  EXPECT_NEAR(de_mech, w_motor - w_visc + w_ext, 1e-5 * scale);
  EXPECT_NEAR(w_elec, w_ohm + e_mag + w_emf, 1e-5 * (std::fabs(w_elec) + w_ohm));
  // The difference is real and proportional to (Ke - Km): treating the back-EMF power as the
  // mechanical power would be off by far more than the tolerance above.
  const double ke_over_km = p.drives[0].back_emf_V_s / p.drives[0].torque_constant_Nm_A;
  EXPECT_NEAR(w_emf, ke_over_km * w_motor, 1e-12 * std::fabs(w_emf));
  EXPECT_GT(std::fabs(w_emf - w_motor), 100.0 * 1e-5 * scale);
}

TEST(Plant, MotorsOffHoldsCurrentAtZero) {
  PlantOptions o;
  o.motors = false;
  Plant plant(RobotParams{}, o);
  plant.reset(PlantState{Vec3(0.2, 0.1, 0.0), Vec3::Zero(), Vec3(3.0, 2.0, 1.0)});
  EXPECT_EQ(plant.state().i_A, Vec3::Zero());
  plant.set_voltage(Vec3(10.0, 10.0, 10.0));
  plant.advance_to(0.5);
  EXPECT_EQ(plant.state().i_A, Vec3::Zero());
  // Without motors the leg falls freely (no back-EMF braking).
  EXPECT_LT(plant.state().q_rad[0], 0.0);
}

TEST(Plant, ShortedMotorsBrakeTheFall) {
  PlantOptions shorted;  // U = 0: terminals shorted, back-EMF current brakes
  PlantOptions open = shorted;
  open.motors = false;
  const PlantState x0{Vec3(0.0, 0.0, 0.0), Vec3::Zero(), Vec3::Zero()};
  Plant a(RobotParams{}, shorted), b(RobotParams{}, open);
  a.reset(x0);
  b.reset(x0);
  a.advance_to(0.3);
  b.advance_to(0.3);
  EXPECT_GT(a.state().q_rad[0], b.state().q_rad[0] + 0.1);  // fell much less far
  // Falling (qd < 0) induces a current whose torque opposes the motion.
  EXPECT_LT(a.state().qd_rad_s[0], -0.1);
  EXPECT_GT(a.state().i_A[0], 0.1);
}

TEST(Plant, TimeIsStepCountTimesDt) {
  PlantOptions o;
  o.dt_s = 2.5e-4;
  Plant plant(RobotParams{}, o);
  plant.reset(PlantState{}, 1.0);
  plant.advance_to(1.5);
  EXPECT_DOUBLE_EQ(plant.time_s(), 1.5);
  plant.advance_to(1.5);  // already there: no step
  EXPECT_DOUBLE_EQ(plant.time_s(), 1.5);
  EXPECT_THROW(Plant(RobotParams{}, PlantOptions{.dt_s = 0.0}), std::invalid_argument);
}

// The band is wide enough that a joint with less than Fs on it cannot jump across it in one
// default step: a torque of 2 Fs (applied torque plus friction) changes qd_j by
// (M^-1)_jj 2 Fs dt, which must stay below the band's full width 2 * band.
TEST(Plant, StictionBandIsNotCrossedInOneStep) {
  const RobotParams p;
  Random rnd(31);
  const RigidModel model(p);
  double worst = 0.0;
  for (int k = 0; k < 2000; ++k) {
    Mat3 M = model.mass_matrix(rnd.vec(-kPi, kPi));
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const DriveParams& d = p.drives[j];
      M(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j)) += d.gear_ratio * d.gear_ratio * d.rotor_inertia_kg_m2;
    }
    const Mat3 Minv = M.inverse();
    for (Eigen::Index j = 0; j < 3; ++j) {
      worst = std::max(worst, Minv(j, j) * 2.0 * p.drives[static_cast<std::size_t>(j)].static_friction_Nm *
                                  PlantOptions{}.dt_s);
    }
  }
  EXPECT_LT(worst, 2.0 * p.stiction_velocity_band_rad_s) << "largest one-step velocity change " << worst;
}

// A run with stick-slip events, voltage steps and external torques, twice: bit-identical.
TEST(Plant, DeterministicBitIdentical) {
  auto run = [] {
    Plant plant(RobotParams{}, PlantOptions{});
    plant.reset(PlantState{Vec3(-1.0, 0.5, -0.2), Vec3::Zero(), Vec3::Zero()});
    for (int k = 0; k < 20000; ++k) {
      const double t = plant.time_s();
      plant.set_voltage(Vec3(k % 5000 < 2500 ? 3.0 : -0.5, 2.0 * std::sin(7.0 * t), 0.6));
      plant.set_external_torque(Vec3(0.0, 0.3 * std::cos(t), 0.0));
      plant.step();
    }
    return plant.state();
  };
  const PlantState a = run(), b = run();
  EXPECT_EQ(std::memcmp(a.q_rad.data(), b.q_rad.data(), sizeof(double) * 3), 0);
  EXPECT_EQ(std::memcmp(a.qd_rad_s.data(), b.qd_rad_s.data(), sizeof(double) * 3), 0);
  EXPECT_EQ(std::memcmp(a.i_A.data(), b.i_A.data(), sizeof(double) * 3), 0);
}

}  // namespace
}  // namespace llrr::sim
