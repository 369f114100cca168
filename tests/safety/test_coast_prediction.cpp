// The coast prediction of fault 14 (firmware/safety/coast_prediction.h) against two
// independent formulations: the linear case's analytic solution (no gravity, no Coulomb
// friction: a joint released at qd comes to rest at q + qd J / b exactly), and the simulated
// plant (sim/plant: the full three-joint chain, the motor circuits with their inductance,
// Karnopp friction with stiction, RK4 at 10 kHz) with the cut joint's winding shorted (or its
// bridge open) and the other two held where they are by stiff clamps, in poses and at speeds
// of each shipped posture (the boards' own controller models).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "firmware/config/board_config.h"
#include "firmware/config/patient_profile.h"
#include "firmware/safety/coast_prediction.h"
#include "sim/dynamics/rigid_model.h"
#include "sim/plant/plant.h"

namespace llrr::firmware {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

double shorted_damping(const sim::DriveParams& d) {
  return d.gear_ratio * d.gear_ratio * d.torque_constant_Nm_A * d.back_emf_V_s / d.resistance_Ohm;
}

// J of joint j alone, from the kinetic energy at unit speed (not the mass matrix the predictor
// reads) plus the rotor's reflected inertia.
double inertia_from_energy(const sim::RobotParams& p, const Vec3& q, std::size_t j) {
  const sim::RigidModel m(p);
  Vec3 e = Vec3::Zero();
  e[static_cast<Eigen::Index>(j)] = 1.0;
  const sim::DriveParams& d = p.drives[j];
  return 2.0 * m.kinetic_energy_J(q, e) + d.gear_ratio * d.gear_ratio * d.rotor_inertia_kg_m2;
}

TEST(CoastPrediction, TheLinearCaseComesToRestAtQPlusQdJOverBExactly) {
  sim::RobotParams p;
  p.gravity_m_s2 = {0.0, 0.0};
  for (auto& d : p.drives) {
    d.coulomb_friction_Nm = 0.0;
    d.static_friction_Nm = 0.0;
  }
  const Vec3 q(-1.2, -0.6, 1.4);
  for (bool shorted : {true, false}) {
    CoastPredictor c;
    c.configure(p, shorted);
    for (std::size_t j = 0; j < 3; ++j) {
      const double b = (shorted ? shorted_damping(p.drives[j]) : 0.0) + p.drives[j].viscous_friction_Nm_s;
      const double J = inertia_from_energy(p, q, j);
      for (double v : {-3.0, -0.4, 0.05, 2.5}) {
        Vec3 qd = Vec3::Zero();
        qd[static_cast<Eigen::Index>(j)] = v;
        const CoastPrediction r = c.predict(j, q, qd);
        const double rest = q[static_cast<Eigen::Index>(j)] + v * J / b;
        const double reach = v > 0.0 ? r.q_max_rad : r.q_min_rad;
        EXPECT_NEAR(reach, rest, 1e-8 * std::fabs(v * J / b)) << "joint " << j << " v " << v << " shorted " << shorted;
        EXPECT_LE(r.steps, CoastPredictor::kSteps);
        // The far side is the start: it never comes back.
        EXPECT_DOUBLE_EQ(v > 0.0 ? r.q_min_rad : r.q_max_rad, q[static_cast<Eigen::Index>(j)]);
      }
    }
  }
}

TEST(CoastPrediction, OpenBridgesCoastFurtherThanShortedWindings) {
  const sim::RobotParams p;
  CoastPredictor brake, open;
  brake.configure(p, true);
  open.configure(p, false);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(brake.damping_Nm_s(j), shorted_damping(p.drives[j]) + p.drives[j].viscous_friction_Nm_s, 1e-12);
    EXPECT_NEAR(open.damping_Nm_s(j), p.drives[j].viscous_friction_Nm_s, 1e-12);
  }
  const Vec3 q(-90 * kDeg, -40 * kDeg, 90 * kDeg);
  const Vec3 qd(0.0, 2.0, 0.0);
  EXPECT_GT(open.predict(1, q, qd).q_max_rad, brake.predict(1, q, qd).q_max_rad + 5 * kDeg);
}

TEST(CoastPrediction, UnconfiguredOrOutOfRangePredictsTheStart) {
  CoastPredictor c;
  const Vec3 q(0.1, 0.2, 0.3), qd(1.0, 1.0, 1.0);
  const CoastPrediction r = c.predict(0, q, qd);
  EXPECT_DOUBLE_EQ(r.q_max_rad, 0.1);
  EXPECT_TRUE(r.settled);
  c.configure(sim::RobotParams{}, true);
  EXPECT_DOUBLE_EQ(c.predict(3, q, qd).q_max_rad, 0.0);
}

// The plant's coast: joint j's drive cut (shorted: U = 0; open: U = the back-EMF, so no
// current), the other joints clamped (two-sided stiff springs at their start angles, which
// hold them within 1e-3 rad), from rest current. Runs until j has stood (|qd| < 1e-3 rad/s)
// for 0.1 s, or for `max_s`.
struct PlantCoast {
  double q_min, q_max, q_end, t_end;
  bool stood;
};

PlantCoast plant_coast(const sim::RobotParams& p, bool shorted, std::size_t j, const Vec3& q, const Vec3& qd,
                       double max_s) {
  sim::PlantEnvironment env;
  env.has_end_stops = true;
  for (std::size_t k = 0; k < 3; ++k) {
    sim::EndStopParams& s = env.end_stops[k];
    s.present = k != j;
    s.min_rad = s.max_rad = q[static_cast<Eigen::Index>(k)];
    s.stiffness_Nm_rad = 2e5;
    s.damping_Nm_s_rad = 200.0;
  }
  sim::PlantOptions o;
  o.dt_s = 1e-4;
  sim::Plant plant(p, o, env);
  sim::PlantState x;
  x.q_rad = q;
  x.qd_rad_s = qd;
  plant.reset(x);
  const auto k = static_cast<Eigen::Index>(j);
  const sim::DriveParams& d = p.drives[j];
  PlantCoast r{q[k], q[k], q[k], 0.0, false};
  double still_since = -1.0;
  while (plant.time_s() < max_s) {
    Vec3 u = Vec3::Zero();
    if (!shorted) u[k] = d.back_emf_V_s * d.gear_ratio * plant.state().qd_rad_s[k];
    plant.set_voltage(u);
    plant.step();
    const double qj = plant.state().q_rad[k];
    r.q_min = std::fmin(r.q_min, qj);
    r.q_max = std::fmax(r.q_max, qj);
    if (std::fabs(plant.state().qd_rad_s[k]) < 1e-3) {
      if (still_since < 0.0) still_since = plant.time_s();
      if (plant.time_s() - still_since >= 0.1) {
        r.stood = true;
        break;
      }
    } else {
      still_since = -1.0;
    }
  }
  r.q_end = plant.state().q_rad[k];
  r.t_end = plant.time_s();
  return r;
}

struct PostureCase {
  const char* board;
  // Poses inside the board's soft limits (model degrees) the coast starts from.
  std::array<std::array<double, 3>, 3> poses_deg;
};

// The prediction of the extreme in the direction of motion agrees with the plant's within
// 2 % of the travel + 0.3 deg (the plant's winding current takes L / R ~ 2 ms to build its
// braking torque, the clamps give a little, stiction is Karnopp's band), on each side.
TEST(CoastPrediction, AgreesWithThePlantWithTheDriveCutInEveryPosture) {
  const PostureCase cases[] = {
      {"board.yaml", {{{-90, -30, 90}, {-60, -5, 60}, {-98, -60, 100}}}},
      {"seated.yaml", {{{-50, -40, 90}, {-30, -90, 70}, {0, -10, 100}}}},
      {"supine.yaml", {{{0, -5, 90}, {40, -60, 60}, {90, -100, 100}}}},
  };
  const PatientProfile patient = reference_patient_profile();
  int n = 0;
  double worst = 0.0;
  for (const PostureCase& pc : cases) {
    const BoardConfig board = load_board_config(std::string(LLRR_SOURCE_DIR) + "/boards/sim/" + pc.board);
    const sim::RobotParams model = controller_model(board, &patient);
    for (bool shorted : {true, false}) {
      CoastPredictor c;
      c.configure(model, shorted);
      for (const auto& pose : pc.poses_deg) {
        const Vec3 q(pose[0] * kDeg, pose[1] * kDeg, pose[2] * kDeg);
        for (std::size_t j = 0; j < 3; ++j) {
          for (double v : {-3.0, -0.8, 0.8, 3.0}) {
            Vec3 qd = Vec3::Zero();
            qd[static_cast<Eigen::Index>(j)] = v;
            const CoastPrediction pr = c.predict(j, q, qd);
            const double max_s = pr.settled ? 20.0 : pr.horizon_s;
            const PlantCoast pl = plant_coast(model, shorted, j, q, qd, max_s);
            const double q0 = q[static_cast<Eigen::Index>(j)];
            const double pred = v > 0.0 ? pr.q_max_rad : pr.q_min_rad;
            const double truth = v > 0.0 ? pl.q_max : pl.q_min;
            const double tol = 0.02 * std::fabs(truth - q0) + 0.3 * kDeg;
            const double err = pred - truth;
            worst = std::fmax(worst, std::fabs(err) / tol);
            ++n;
            EXPECT_NEAR(pred, truth, tol) << pc.board << (shorted ? " brake" : " float") << " pose (" << pose[0]
                                          << ", " << pose[1] << ", " << pose[2] << ") joint " << j << " qd " << v
                                          << ": predicted " << pred / kDeg << " deg, plant " << truth / kDeg
                                          << " deg (settled " << pr.settled << ", horizon " << pr.horizon_s
                                          << " s, plant stood " << pl.stood << " at " << pl.t_end << " s)";
            if (shorted && pr.settled && pl.stood) {
              EXPECT_NEAR(pr.q_end_rad, pl.q_end, 0.02 * std::fabs(pl.q_end - q0) + 0.5 * kDeg)
                  << pc.board << " joint " << j << " qd " << v << (shorted ? " brake" : " float");
            }
          }
        }
      }
    }
  }
  std::printf("[figures] %d coasts against the plant, worst error %.2f of the tolerance\n", n, worst);
}

}  // namespace
}  // namespace llrr::firmware
