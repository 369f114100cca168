// The patient's torques one by one: passive stiffness at the ROM ends, the spastic catch and
// its release, the scripted effort. Expectations are written from the models' definitions
// (sim/README.md), not from the implementation.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sim/patient/effort_script.h"
#include "sim/patient/passive_torque.h"
#include "sim/patient/spasticity.h"
#include "sim/plant/plant.h"

namespace llrr::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

PassiveJointParams knee_like() {
  PassiveJointParams p;
  p.rom_min_rad = -138.0 * kDeg;
  p.rom_max_rad = 5.0 * kDeg;
  p.edge_torque_Nm = 3.0;
  p.edge_width_rad = 5.0 * kDeg;
  p.damping_Nm_s_rad = 0.3;
  return p;
}

// The textbook double exponential without the implementation's cut-off and cap.
double double_exponential(const PassiveJointParams& p, double q) {
  return p.edge_torque_Nm * (std::exp((p.rom_min_rad - q) / p.edge_width_rad) -
                             std::exp((q - p.rom_max_rad) / p.edge_width_rad));
}

TEST(PassiveTorque, ConstantsAreTheExponentials) {
  EXPECT_DOUBLE_EQ(kPassiveCutoffValue, std::exp(-kPassiveCutoffWidths));
  EXPECT_DOUBLE_EQ(kPassiveCapValue, std::exp(kPassiveCapWidths));
}

TEST(PassiveTorque, PushesBackIntoTheRangeAtBothEnds) {
  const PassiveJointParams p = knee_like();
  EXPECT_LT(passive_torque_Nm(p, p.rom_max_rad + 2.0 * kDeg, 0.0), 0.0);
  EXPECT_GT(passive_torque_Nm(p, p.rom_min_rad - 2.0 * kDeg, 0.0), 0.0);
  // At a ROM end it is the edge torque (the far end's and the cut-off's share: < 1e-3 of it).
  EXPECT_NEAR(passive_torque_Nm(p, p.rom_max_rad, 0.0), -p.edge_torque_Nm, 1e-3 * p.edge_torque_Nm);
  EXPECT_NEAR(passive_torque_Nm(p, p.rom_min_rad, 0.0), p.edge_torque_Nm, 1e-3 * p.edge_torque_Nm);
  // Mid-range: nothing but damping, which opposes the motion.
  const double mid = 0.5 * (p.rom_min_rad + p.rom_max_rad);
  EXPECT_EQ(passive_torque_Nm(p, mid, 0.0), 0.0);
  EXPECT_DOUBLE_EQ(passive_torque_Nm(p, mid, 2.0), -0.6);
  EXPECT_DOUBLE_EQ(passive_torque_Nm(p, mid, -1.0), 0.3);
}

TEST(PassiveTorque, GrowsEFoldPerWidthUpToTheCap) {
  const PassiveJointParams p = knee_like();
  const double w = p.edge_width_rad;
  const double c = std::exp(-kPassiveCutoffWidths);
  for (double a = -6.0; a <= kPassiveCapWidths; a += 0.5) {
    const double q = p.rom_max_rad + a * w;
    SCOPED_TRACE(a);
    // The cut-off shifts each edge's term by E e^-cutoff, no more.
    EXPECT_NEAR(passive_torque_Nm(p, q, 0.0), double_exponential(p, q), 1.0001 * c * p.edge_torque_Nm);
    // Beyond the edge: e-fold per width (the shift changes the ratio by < 3 e^-cutoff).
    if (a >= 0.0 && a + 1.0 <= kPassiveCapWidths) {
      EXPECT_NEAR(passive_torque_Nm(p, q + w, 0.0) / passive_torque_Nm(p, q, 0.0), std::numbers::e, 3.0 * c);
    }
  }
  // Beyond the cap it continues along its tangent: constant stiffness E e^cap / w, finite.
  const double q_cap = p.rom_max_rad + kPassiveCapWidths * w;
  const double k_cap = p.edge_torque_Nm * std::exp(kPassiveCapWidths) / w;
  const double dq = 1e-3;
  EXPECT_NEAR((passive_torque_Nm(p, q_cap + 2.0 * dq, 0.0) - passive_torque_Nm(p, q_cap + dq, 0.0)) / dq, -k_cap, 1e-6 * k_cap);
  EXPECT_TRUE(std::isfinite(passive_torque_Nm(p, 1e6, 0.0)));
  EXPECT_LT(passive_torque_Nm(p, 1e6, 0.0), 0.0);
}

TEST(PassiveTorque, ContinuousAndMonotoneAcrossTheWholeRange) {
  const PassiveJointParams p = knee_like();
  double prev = passive_torque_Nm(p, -4.0, 0.0);
  double worst_jump = 0.0;
  for (double q = -4.0 + 1e-5; q < 2.0; q += 1e-5) {
    const double t = passive_torque_Nm(p, q, 0.0);
    EXPECT_LE(t, prev);  // stiffness never negative
    worst_jump = std::max(worst_jump, prev - t);
    prev = t;
  }
  // The steepest slope is the cap's stiffness: no step anywhere bigger than it allows.
  EXPECT_LT(worst_jump, 1.01 * p.edge_torque_Nm * std::exp(kPassiveCapWidths) / p.edge_width_rad * 1e-5);
}

SpasticityParams quadriceps() {
  SpasticityParams s;
  s.present = true;
  s.threshold_rad_s = 40.0 * kDeg;
  s.gain_Nm_s_rad = 3.0;
  s.catch_torque_max_Nm = 6.0;
  s.release_s = 0.3;
  s.stretch = StretchDirection::kDecreasing;
  return s;
}

TEST(Spasticity, CatchesOnlyAboveThresholdInTheStretchDirection) {
  const SpasticityParams p = quadriceps();
  SpasticityState s;
  update_spasticity(p, 3000, -0.99 * p.threshold_rad_s, s);
  EXPECT_FALSE(s.caught);
  update_spasticity(p, 3000, +3.0 * p.threshold_rad_s, s);  // fast, but shortening the muscle
  EXPECT_FALSE(s.caught);
  EXPECT_EQ(spastic_torque_Nm(p, s.caught, -2.0), 0.0);
  update_spasticity(p, 3000, -1.01 * p.threshold_rad_s, s);
  EXPECT_TRUE(s.caught);
  EXPECT_EQ(s.catches, 1u);
  // Caught: resists the stretch with gain x speed, capped; nothing against shortening.
  EXPECT_DOUBLE_EQ(spastic_torque_Nm(p, true, -1.0), 3.0);
  EXPECT_DOUBLE_EQ(spastic_torque_Nm(p, true, -5.0), 6.0);
  EXPECT_EQ(spastic_torque_Nm(p, true, 1.0), 0.0);
  SpasticityParams both = p;
  both.stretch = StretchDirection::kBoth;
  EXPECT_DOUBLE_EQ(spastic_torque_Nm(both, true, 1.0), -3.0);
  EXPECT_DOUBLE_EQ(spastic_torque_Nm(both, true, -1.0), 3.0);
}

TEST(Spasticity, ReleasesAfterReleaseTimeBelowThreshold) {
  const SpasticityParams p = quadriceps();
  SpasticityState s;
  update_spasticity(p, 5, -2.0, s);
  ASSERT_TRUE(s.caught);
  for (int k = 0; k < 4; ++k) {
    update_spasticity(p, 5, -0.1, s);
    EXPECT_TRUE(s.caught) << k;
  }
  update_spasticity(p, 5, 0.0, s);  // fifth step below
  EXPECT_FALSE(s.caught);
  // A new fast stretch during the countdown restarts it.
  update_spasticity(p, 5, -2.0, s);
  for (int k = 0; k < 3; ++k) update_spasticity(p, 5, 0.0, s);
  update_spasticity(p, 5, -2.0, s);
  for (int k = 0; k < 4; ++k) update_spasticity(p, 5, 0.0, s);
  EXPECT_TRUE(s.caught);
  EXPECT_EQ(s.catches, 2u);
}

// In the plant: a bare knee drive flung into flexion with spasticity on it. The catch happens
// in the first step, brakes the joint, and releases release_s after the speed fell below
// the threshold.
TEST(Spasticity, PlantCatchesBrakesAndReleasesOnTime) {
  PlantOptions o;
  o.links = false;
  o.friction = false;
  o.motors = false;
  PlantEnvironment env;
  env.has_patient = true;
  for (auto& ps : env.passive) {
    ps.edge_torque_Nm = 0.0;
    ps.damping_Nm_s_rad = 0.0;
  }
  env.spasticity[1] = quadriceps();
  Plant plant(RobotParams{}, o, env);
  plant.reset(PlantState{Vec3::Zero(), Vec3(0.0, -3.0, 0.0), Vec3::Zero()});
  plant.step();
  ASSERT_EQ(plant.spasticity_caught_mask(), 0b010);
  // Caught, gain 3 N m s/rad on J = Kg^2 Im: qd decays as exp(-gain t / J) while below the cap.
  const double J = 19.0 * 19.0 * 2.5e-5;
  double t_below = -1.0, t_release = -1.0;
  while (plant.time_s() < 2.0) {
    plant.step();
    const double qd = plant.state().qd_rad_s[1];
    if (t_below < 0.0 && -qd <= env.spasticity[1].threshold_rad_s) t_below = plant.time_s();
    if (t_release < 0.0 && plant.spasticity_caught_mask() == 0) t_release = plant.time_s();
  }
  ASSERT_GT(t_below, 0.0);
  ASSERT_GT(t_release, 0.0);
  // The cap (6 N m) holds until gain x speed < 6, i.e. |qd| < 2 rad/s; then exponential.
  const double t_cap = (3.0 - 2.0) * J / 6.0;
  const double t_expected_below = t_cap + J / 3.0 * std::log(2.0 / env.spasticity[1].threshold_rad_s);
  EXPECT_NEAR(t_below, t_expected_below, 2e-4);
  EXPECT_NEAR(t_release - t_below, env.spasticity[1].release_s, 1.5e-4);
  EXPECT_EQ(plant.spasticity_catch_count()[1], 1u);
  EXPECT_EQ(plant.spasticity_catch_count()[0], 0u);
}

EffortScript scripted() {
  EffortScript e;
  e.time.count = 4;
  e.time.x = {0.5, 1.0, 1.0, 3.0};
  e.time.torque_Nm = {1.0, 2.0, -1.0, 0.0};
  return e;
}

TEST(EffortScript, TimeCurveReproducesItsPointsAndHoldsItsEnds) {
  const EffortScript e = scripted();
  EXPECT_DOUBLE_EQ(scripted_torque_Nm(e, 0.0), 1.0);   // before the first point
  EXPECT_DOUBLE_EQ(scripted_torque_Nm(e, 0.5), 1.0);
  EXPECT_DOUBLE_EQ(scripted_torque_Nm(e, 0.75), 1.5);  // linear between points
  EXPECT_DOUBLE_EQ(scripted_torque_Nm(e, 0.999999), 1.999998);
  EXPECT_DOUBLE_EQ(scripted_torque_Nm(e, 1.0), -1.0);  // equal times: a step
  EXPECT_DOUBLE_EQ(scripted_torque_Nm(e, 2.0), -0.5);
  EXPECT_DOUBLE_EQ(scripted_torque_Nm(e, 3.0), 0.0);
  EXPECT_DOUBLE_EQ(scripted_torque_Nm(e, 100.0), 0.0);  // after the last point
}

TEST(EffortScript, PhaseCurveIsPeriodicFromItsStart) {
  EffortScript e;
  e.phase.count = 3;
  e.phase.x = {0.0, 0.25, 0.5};
  e.phase.torque_Nm = {0.0, 2.0, 0.0};
  e.period_s = 2.0;
  e.phase_start_s = 1.0;
  EXPECT_EQ(scripted_torque_Nm(e, 0.99), 0.0);  // not started
  for (int cycle = 0; cycle < 3; ++cycle) {
    const double t0 = 1.0 + 2.0 * cycle;
    SCOPED_TRACE(cycle);
    EXPECT_NEAR(scripted_torque_Nm(e, t0), 0.0, 1e-12);
    EXPECT_NEAR(scripted_torque_Nm(e, t0 + 0.25), 1.0, 1e-12);
    EXPECT_NEAR(scripted_torque_Nm(e, t0 + 0.5), 2.0, 1e-12);
    EXPECT_NEAR(scripted_torque_Nm(e, t0 + 1.0), 0.0, 1e-12);
    EXPECT_NEAR(scripted_torque_Nm(e, t0 + 1.5), 0.0, 1e-12);  // from 50 % it wraps to 0 % at 0
  }
  // Time and phase parts add.
  e.time = scripted().time;
  EXPECT_NEAR(scripted_torque_Nm(e, 1.5), 2.0 + (-0.75), 1e-12);
}

TEST(EffortScript, AssistHelpsOrResistsWithinItsLimit) {
  EffortScript e;
  e.assist_gain_Nm_s_rad = 2.0;
  e.assist_torque_max_Nm = 3.0;
  EXPECT_DOUBLE_EQ(assist_torque_Nm(e, 1.0), 2.0);   // with the motion: helps
  EXPECT_DOUBLE_EQ(assist_torque_Nm(e, -4.0), -3.0);
  e.assist_gain_Nm_s_rad = -2.0;
  EXPECT_DOUBLE_EQ(assist_torque_Nm(e, 1.0), -2.0);  // against it: resists
  EXPECT_DOUBLE_EQ(assist_torque_Nm(e, -4.0), 3.0);
}

// The plant samples the script once per step, at the step's midpoint: a bare drive with no
// other torque gains exactly the integral of that piecewise-constant torque over J.
TEST(EffortScript, PlantAppliesTheScriptAtEachStepsMidpoint) {
  PlantOptions o;
  o.links = false;
  o.friction = false;
  o.motors = false;
  PlantEnvironment env;
  env.has_patient = true;
  for (auto& ps : env.passive) {
    ps.edge_torque_Nm = 0.0;
    ps.damping_Nm_s_rad = 0.0;
  }
  env.effort[2] = scripted();
  Plant plant(RobotParams{}, o, env);
  plant.reset(PlantState{});
  const double J = 19.0 * 19.0 * 2.5e-5, h = o.dt_s;
  double impulse = 0.0;
  while (plant.time_s() < 3.5) {
    EXPECT_DOUBLE_EQ(plant.patient_torque_Nm(plant.state())[2], scripted_torque_Nm(env.effort[2], plant.time_s() + 0.5 * h));
    impulse += scripted_torque_Nm(env.effort[2], plant.time_s() + 0.5 * h) * h;
    plant.step();
  }
  EXPECT_NEAR(plant.state().qd_rad_s[2], impulse / J, 1e-9);
  // The script's own integral: 0.5 s at 1, 0.5 s from 1 to 2, 2 s from -1 to 0, then 0.
  EXPECT_NEAR(impulse, 0.5 + 0.75 - 1.0, 1e-9);
}

}  // namespace
}  // namespace llrr::sim
