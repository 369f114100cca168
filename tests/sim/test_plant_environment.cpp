// The plant in a world: end stops, winding temperature, the patient's leg. Expectations
// are analytic (penetration = torque / stiffness, the first-order thermal step with R(T)) or
// come from an independent model (the rigid model of plant_robot_params).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <string>

#include "sim/drive/dc_drive.h"
#include "sim/plant/plant.h"
#include "sim/world/plant_world.h"
#include "sim/world/world_yaml.h"

namespace llrr::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

World nominal() { return load_world(std::string(LLRR_SOURCE_DIR) + "/boards/sim/worlds/nominal.yaml"); }

PlantOptions bare_rotors() {
  PlantOptions o;
  o.links = false;
  o.friction = false;
  o.motors = false;
  return o;
}

PlantEnvironment stops_only(double lo, double hi) {
  PlantEnvironment env;
  env.has_end_stops = true;
  for (auto& s : env.end_stops) s = EndStopParams{true, lo, hi, 3000.0, 30.0};
  return env;
}

// Pushed slowly into the stop, each joint comes to rest at penetration = torque / stiffness,
// and the recorded peak is the contact torque at rest.
TEST(EndStops, RestAtTheAnalyticPenetration) {
  const PlantEnvironment env = stops_only(-0.5, 0.5);
  Plant plant(RobotParams{}, bare_rotors(), env);
  plant.reset(PlantState{Vec3(0.5, -0.5, 0.5), Vec3::Zero(), Vec3::Zero()});
  const Vec3 tau(10.0, -8.0, 25.0);
  constexpr double kRamp_s = 2.0;
  double worst_pull = 0.0;
  Vec3 peak = Vec3::Zero();
  while (plant.time_s() < 3.0) {
    // A half-cosine ramp over 2 s, then held for 1 s.
    const double s = std::min(1.0, plant.time_s() / kRamp_s);
    plant.set_external_torque(tau * 0.5 * (1.0 - std::cos(std::numbers::pi * s)));
    plant.step();
    const PlantState& x = plant.state();
    for (Eigen::Index j = 0; j < 3; ++j) {
      // Independent contact torque from the state: spring + damper while penetrating.
      const double up = x.q_rad[j] - 0.5, down = -0.5 - x.q_rad[j];
      double f = 0.0;
      if (up > 0.0) f = std::min(0.0, -3000.0 * up - 30.0 * x.qd_rad_s[j]);
      if (down > 0.0) f = std::max(0.0, 3000.0 * down - 30.0 * x.qd_rad_s[j]);
      peak[j] = std::max(peak[j], std::fabs(f));
      worst_pull = std::max(worst_pull, (up > 0.0 ? f : -f) > 0.0 ? 1.0 : 0.0);
    }
  }
  EXPECT_EQ(worst_pull, 0.0);
  EXPECT_NEAR(plant.state().q_rad[0], 0.5 + 10.0 / 3000.0, 1e-9);
  EXPECT_NEAR(plant.state().q_rad[1], -0.5 - 8.0 / 3000.0, 1e-9);
  EXPECT_NEAR(plant.state().q_rad[2], 0.5 + 25.0 / 3000.0, 1e-9);
  // Contact torque = applied - J qdd (a bare rotor, nothing else acts), and quasi-statically
  // qdd ~ (d^2 tau / dt^2) / k <= |tau| (pi / 2 T)^2 / k: the peak exceeds the applied torque
  // by at most J times that (x2 for the damper's lag).
  const double J = 19.0 * 19.0 * 2.5e-5;
  for (Eigen::Index j = 0; j < 3; ++j) {
    const double overshoot = 2.0 * J * std::fabs(tau[j]) * std::pow(std::numbers::pi / (2.0 * kRamp_s), 2) / 3000.0;
    EXPECT_NEAR(plant.end_stop_peak_torque_Nm()[j], peak[j], 1e-12);
    EXPECT_GE(plant.end_stop_peak_torque_Nm()[j], std::fabs(tau[j]) - 1e-9);
    EXPECT_LE(plant.end_stop_peak_torque_Nm()[j], std::fabs(tau[j]) + overshoot);
  }
  EXPECT_NEAR(plant.end_stop_torque_Nm(plant.state())[1], 8.0, 1e-6);
}

// A joint leaving the stop fast: the damper would pull it back in; the stop never does.
TEST(EndStops, NeverPullsALeavingJoint) {
  const PlantEnvironment env = stops_only(-0.5, 0.5);
  const Plant plant(RobotParams{}, bare_rotors(), env);
  const PlantState leaving{Vec3(0.501, -0.501, 0.5001), Vec3(-5.0, 5.0, -1.0), Vec3::Zero()};
  const Vec3 f = plant.end_stop_torque_Nm(leaving);
  EXPECT_EQ(f[0], 0.0);  // 3000 x 0.001 - 30 x 5 would pull
  EXPECT_EQ(f[1], 0.0);
  EXPECT_EQ(f[2], 0.0);
  const PlantState entering{Vec3(0.501, -0.501, 0.0), Vec3(1.0, -1.0, 0.0), Vec3::Zero()};
  EXPECT_DOUBLE_EQ(plant.end_stop_torque_Nm(entering)[0], -3000.0 * 0.001 - 30.0);
  EXPECT_DOUBLE_EQ(plant.end_stop_torque_Nm(entering)[1], 3000.0 * 0.001 + 30.0);
  EXPECT_EQ(plant.end_stop_torque_Nm(entering)[2], 0.0);
}

// The whole leg (robot + patient, gravity, no friction, motors open) thrown into the knee
// and hip stops: links + rotors + spring energy never grows, and the damper takes energy.
TEST(EndStops, EnergyNeverGrowsInDampedContact) {
  World w = nominal();
  PlantOptions o;
  o.friction = false;
  o.motors = false;
  PlantEnvironment env = environment_from(w);
  env.has_patient = false;  // the leg's masses stay (plant_robot_params); no passive torque
  env.has_thermal = false;
  Plant plant(plant_robot_params(w), o, env);
  plant.reset(PlantState{Vec3(-100.0 * kDeg, -110.0 * kDeg, 120.0 * kDeg), Vec3(-2.0, -4.0, 6.0), Vec3::Zero()});
  const auto energy = [&] { return plant.mechanical_energy_J() + plant.end_stop_energy_J(plant.state()); };
  const double e0 = energy();
  double prev = e0, worst_rise = 0.0;
  while (plant.time_s() < 3.0) {
    plant.step();
    const double e = energy();
    worst_rise = std::max(worst_rise, e - prev);
    prev = e;
  }
  std::printf("E0 = %.4f J, after 3 s %.4f J, largest rise in one step %.3g J\n", e0, prev, worst_rise);
  EXPECT_LE(worst_rise, 1e-9 * std::fabs(e0)) << "E0 = " << e0;
  // It really hit the stops and lost energy there.
  EXPECT_GT(plant.end_stop_peak_torque_Nm()[1], 10.0);
  EXPECT_GT(plant.end_stop_peak_torque_Nm()[2], 1.0);
  EXPECT_LT(prev, e0 - 1.0);
}

// The stiffest, least inert joint in contact sets the fastest eigenvalue of the plant:
// RK4 is stable for |lambda| h up to 2.78 on the real axis (2.83 on the imaginary one).
// Linearised at every joint in contact, the plant stays far inside, with and without the leg.
TEST(EndStops, ContactStaysFarInsideTheRk4StabilityRegion) {
  World w = nominal();
  for (const bool patient : {true, false}) {
    SCOPED_TRACE(patient);
    w.patient.present = patient;
    const Plant plant(plant_robot_params(w), PlantOptions{}, environment_from(w));
    const double h = plant.options().dt_s;
    // Just inside each stop, slipping (outside the stiction band: a smooth derivative).
    PlantState x{Vec3(w.end_stops[0].max_rad + 0.005, w.end_stops[1].min_rad - 0.005, w.end_stops[2].max_rad + 0.005),
                 Vec3(0.05, -0.05, 0.05), Vec3(1.0, -1.0, 1.0)};
    Eigen::Matrix<double, 9, 9> A;
    const double eps = 1e-7;
    for (int c = 0; c < 9; ++c) {
      PlantState xp = x, xm = x, dp, dm;
      Vec3* vp = c < 3 ? &xp.q_rad : (c < 6 ? &xp.qd_rad_s : &xp.i_A);
      Vec3* vm = c < 3 ? &xm.q_rad : (c < 6 ? &xm.qd_rad_s : &xm.i_A);
      (*vp)[c % 3] += eps;
      (*vm)[c % 3] -= eps;
      plant.derivative(xp, dp);
      plant.derivative(xm, dm);
      A.col(c) << (dp.q_rad - dm.q_rad) / (2 * eps), (dp.qd_rad_s - dm.qd_rad_s) / (2 * eps),
          (dp.i_A - dm.i_A) / (2 * eps);
    }
    const double fastest = A.eigenvalues().cwiseAbs().maxCoeff();
    RecordProperty(patient ? "max_lambda_h_with_leg" : "max_lambda_h_robot_only", std::to_string(fastest * h));
    std::printf("fastest eigenvalue %s: |lambda| = %.0f 1/s, |lambda| h = %.3f\n", patient ? "with leg" : "robot only",
                fastest, fastest * h);
    EXPECT_LT(fastest * h, 0.5);
  }
}

// ---- winding temperature ----

// A stalled drive fed the voltage that keeps its current at i0 (U = R(T) i0, as a current
// controller would): the temperature follows the closed-form first-order step of
//   C dT/dt = i0^2 R_ref (1 + alpha (T - T_ref)) - (T - T_amb) / R_th,
// linear in T: with theta = T - T_amb, T_ref = T_amb, P0 = i0^2 R_ref, beta = alpha P0 R_th,
//   theta(t) = theta_ss (1 - exp(-(1 - beta) t / tau)),  theta_ss = P0 R_th / (1 - beta).
TEST(WindingThermal, ConstantCurrentFollowsTheClosedFormStep) {
  RobotParams p;
  for (auto& d : p.drives) d.static_friction_Nm = d.coulomb_friction_Nm = 100.0;  // held still
  PlantOptions o;
  o.links = false;
  PlantEnvironment env;
  env.has_thermal = true;
  for (auto& t : env.thermal) t = ThermalParams{25.0, 25.0, 3.0, 0.5, 25.0, 0.0039};
  Plant plant(p, o, env);
  const Vec3 i0(2.0, 5.0, 8.0);  // beta = 0.056, 0.35, 0.90: mild to near runaway
  plant.reset(PlantState{Vec3::Zero(), Vec3::Zero(), i0});
  const double R = p.drives[0].resistance_Ohm, tau = 0.5, Rth = 3.0, alpha = 0.0039, h = o.dt_s;
  double worst = 0.0;
  Vec3 theta_ss;
  for (Eigen::Index j = 0; j < 3; ++j) {
    const double beta = alpha * i0[j] * i0[j] * R * Rth;
    theta_ss[j] = i0[j] * i0[j] * R * Rth / (1.0 - beta);
  }
  while (plant.time_s() < 40.0) {
    plant.set_voltage(plant.winding_resistance_Ohm().cwiseProduct(i0));
    plant.step();
    for (Eigen::Index j = 0; j < 3; ++j) {
      const double beta = alpha * i0[j] * i0[j] * R * Rth;
      const double expected = 25.0 + theta_ss[j] * (1.0 - std::exp(-(1.0 - beta) * plant.time_s() / tau));
      // Explicit Euler's global error on a first-order lag is below h / (2 tau_eff) of the step.
      const double bound = h * (1.0 - beta) / tau * theta_ss[j];
      worst = std::max(worst, std::fabs(plant.winding_temperature_C()[j] - expected) / bound);
    }
  }
  EXPECT_EQ(plant.state().i_A, i0);  // the current really stayed constant
  EXPECT_EQ(plant.state().qd_rad_s, Vec3::Zero());
  EXPECT_LT(worst, 1.0);
  // Steady state T_amb + i^2 R R_th / (1 - alpha i^2 R R_th): Euler's fixed point is exact.
  // 40 s are 75 and 52 effective time constants of the first two joints (the third, at
  // beta = 0.9, has tau_eff = 5 s: only the step above covers it).
  EXPECT_NEAR(plant.winding_temperature_C()[0], 25.0 + theta_ss[0], 1e-9 * theta_ss[0]);
  EXPECT_NEAR(plant.winding_temperature_C()[1], 25.0 + theta_ss[1], 1e-6 * theta_ss[1]);
  EXPECT_EQ(plant.peak_winding_temperature_C(), plant.winding_temperature_C());  // it only rose
  // R(T) is what the circuit used: copper, 0.39 %/K.
  EXPECT_NEAR(plant.winding_resistance_Ohm()[1], R * (1.0 + alpha * (plant.winding_temperature_C()[1] - 25.0)), 1e-12);
}

TEST(WindingThermal, CoolsTowardsAmbientAndKeepsThePeak) {
  PlantEnvironment env;
  env.has_thermal = true;
  for (auto& t : env.thermal) t = ThermalParams{20.0, 20.0, 3.0, 1.0, 25.0, 0.0039};
  Plant plant(RobotParams{}, bare_rotors(), env);  // motors off: no current, no heat
  plant.reset(PlantState{});
  plant.set_winding_temperature_C(Vec3(80.0, 60.0, 20.0));
  plant.advance_to(1.0);
  EXPECT_NEAR(plant.winding_temperature_C()[0], 20.0 + 60.0 * std::exp(-1.0), 60.0 * 1e-4);
  EXPECT_NEAR(plant.winding_temperature_C()[1], 20.0 + 40.0 * std::exp(-1.0), 40.0 * 1e-4);
  EXPECT_EQ(plant.winding_temperature_C()[2], 20.0);
  EXPECT_EQ(plant.peak_winding_temperature_C(), Vec3(80.0, 60.0, 20.0));
  plant.reset(PlantState{});
  EXPECT_EQ(plant.winding_temperature_C(), Vec3::Constant(20.0));
}

// Without an environment the plant is today's plant, bit for bit.
TEST(PlantEnvironmentNone, DefaultEnvironmentChangesNothing) {
  const PlantState x0{Vec3(-1.2, 0.4, 0.2), Vec3(0.3, -0.2, 0.5), Vec3(1.0, 0.5, -0.5)};
  Plant a(RobotParams{}, PlantOptions{});
  Plant b(RobotParams{}, PlantOptions{}, PlantEnvironment{});
  a.reset(x0);
  b.reset(x0);
  for (int k = 0; k < 5000; ++k) {
    const Vec3 u(6.0 * std::sin(0.002 * k), 3.0, -2.0);
    a.set_voltage(u);
    b.set_voltage(u);
    a.step();
    b.step();
  }
  EXPECT_EQ(a.state().q_rad, b.state().q_rad);
  EXPECT_EQ(a.state().i_A, b.state().i_A);
  EXPECT_EQ(b.end_stop_peak_torque_Nm(), Vec3::Zero());
  EXPECT_EQ(b.patient_torque_Nm(b.state()), Vec3::Zero());
  EXPECT_EQ(b.winding_resistance_Ohm(), Vec3::Constant(RobotParams{}.drives[0].resistance_Ohm));
}

// ---- the patient's leg ----

// With a patient, the plant's acceleration is that of the rigid model of
// plant_robot_params (robot + leg) plus rotors, under motor, gravity, Coriolis and the
// patient's passive torque written out here from its definition.
TEST(PatientLeg, DynamicsAreTheRigidModelOfTheAttachedLeg) {
  const World w = nominal();
  const RobotParams rp = plant_robot_params(w);
  PlantOptions o;
  o.friction = false;
  Plant plant(rp, o, environment_from(w));
  const RigidModel rigid(rp);
  const RigidModel robot_only(w.robot);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    // Anywhere between the end stops up to 3 widths beyond the ROM (the double exponential
    // holds up to the 4-width cap there), any speed, any current.
    PlantState x;
    for (Eigen::Index j = 0; j < 3; ++j) {
      const EndStopParams& s = w.end_stops[static_cast<std::size_t>(j)];
      const PassiveJointParams& p = w.patient.passive[static_cast<std::size_t>(j)];
      const double lo = std::max(s.min_rad, p.rom_min_rad - 3.0 * p.edge_width_rad);
      const double hi = std::min(s.max_rad, p.rom_max_rad + 3.0 * p.edge_width_rad);
      x.q_rad[j] = lo + (hi - lo) * u(rng);
      x.qd_rad_s[j] = -3.0 + 6.0 * u(rng);
      x.i_A[j] = -10.0 + 20.0 * u(rng);
    }
    PlantState dx;
    plant.derivative(x, dx);
    RigidTerms r;
    rigid.compute(x.q_rad, x.qd_rad_s, r);
    Mat3 M = r.M;
    Vec3 tau = -r.C_qd - r.G;
    for (Eigen::Index j = 0; j < 3; ++j) {
      const auto uj = static_cast<std::size_t>(j);
      const DriveParams& d = rp.drives[uj];
      const PassiveJointParams& p = w.patient.passive[uj];
      M(j, j) += d.gear_ratio * d.gear_ratio * d.rotor_inertia_kg_m2;
      tau[j] += d.gear_ratio * d.torque_constant_Nm_A * x.i_A[j];
      tau[j] += p.edge_torque_Nm * (std::exp((p.rom_min_rad - x.q_rad[j]) / p.edge_width_rad) -
                                    std::exp((x.q_rad[j] - p.rom_max_rad) / p.edge_width_rad)) -
                p.damping_Nm_s_rad * x.qd_rad_s[j];
    }
    // Tolerance: the passive model's cut-off shifts it by at most 2 E e^-8 per joint (E <= 5).
    const Vec3 tau_plant = M * dx.qd_rad_s;
    EXPECT_LT((tau_plant - tau).cwiseAbs().maxCoeff(), 2.0 * 5.0 * std::exp(-kPassiveCutoffWidths)) << k;
    // ... and the leg really is in it: the robot alone has a different inertia.
    EXPECT_GT((robot_only.mass_matrix(x.q_rad) - r.M).cwiseAbs().maxCoeff(), 0.1);
  }
}

}  // namespace
}  // namespace llrr::sim

namespace llrr::sim {
namespace {

// The spastic world's numbers against cpm-knee: a knee flexion sweep 0 -> 60 deg on a
// minimum-jerk profile at a 30 deg/s mean (firmware/exercise/builtin/cpm-knee.yaml) catches;
// the same sweep at 15 deg/s does not. The plant is driven by a stiff PD on the voltages.
int knee_catches_in_flexion_sweep(double mean_speed_deg_s, double* peak_speed_deg_s) {
  const World w = load_world(std::string(LLRR_SOURCE_DIR) + "/boards/sim/worlds/spastic.yaml");
  Plant plant(plant_robot_params(w), PlantOptions{}, environment_from(w));
  const Vec3 q0 = Vec3(w.start.q_rad[0], w.start.q_rad[1], w.start.q_rad[2]);
  plant.reset(PlantState{q0, Vec3::Zero(), Vec3::Zero()});
  const double D = -60.0 * kDeg, T = 60.0 / mean_speed_deg_s;
  *peak_speed_deg_s = 0.0;
  while (plant.time_s() < T + 1.0) {
    const double tau = std::min(1.0, plant.time_s() / T);
    Vec3 q_ref = q0, qd_ref = Vec3::Zero();
    q_ref[1] += D * (10 * std::pow(tau, 3) - 15 * std::pow(tau, 4) + 6 * std::pow(tau, 5));
    qd_ref[1] = tau < 1.0 ? D / T * (30 * tau * tau - 60 * std::pow(tau, 3) + 30 * std::pow(tau, 4)) : 0.0;
    const PlantState& x = plant.state();
    const Vec3 u = (400.0 * (q_ref - x.q_rad) + 20.0 * (qd_ref - x.qd_rad_s)).cwiseMax(-24.0).cwiseMin(24.0);
    plant.set_voltage(u);
    plant.step();
    *peak_speed_deg_s = std::max(*peak_speed_deg_s, -plant.state().qd_rad_s[1] / kDeg);
  }
  EXPECT_EQ(plant.spasticity_catch_count()[0], 0u);  // the hip is not spastic
  return static_cast<int>(plant.spasticity_catch_count()[1]);
}

TEST(SpasticWorld, CpmKneeSpeedCatchesASlowSweepDoesNot) {
  double peak = 0.0;
  EXPECT_GE(knee_catches_in_flexion_sweep(30.0, &peak), 1);
  EXPECT_GT(peak, 40.0);  // the sweep really passed the threshold (1.875 x 30 = 56 deg/s)
  EXPECT_EQ(knee_catches_in_flexion_sweep(15.0, &peak), 0);
  EXPECT_LT(peak, 40.0);
  EXPECT_GT(peak, 20.0);
}

}  // namespace
}  // namespace llrr::sim
