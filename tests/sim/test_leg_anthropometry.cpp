// The patient's leg: de Leva's table reproduced for its own reference subjects, and the robot
// with the leg attached checked against the linearity of the dynamics in the body parameters
// (M, C and G of robot + leg = those of the robot alone + those of the leg alone).
#include <gtest/gtest.h>

#include "random_states.h"
#include "sim/anthropometry/leg_anthropometry.h"
#include "sim/dynamics/rigid_model.h"

namespace llrr::sim {
namespace {

// de Leva 1996, Table 4, male reference subject (1.741 m, 73.0 kg): thigh 422.2 mm, 14.16 %,
// COM 40.95 %, r_g 32.9 %; foot 258.1 mm, 1.37 %.
TEST(LegAnthropometry, ReproducesTheTableForItsReferenceSubject) {
  const LegSegments m = leg_segments(1.741, 73.0, Sex::kMale);
  EXPECT_NEAR(m[0].length_m, 0.4222, 1e-12);
  EXPECT_NEAR(m[0].mass_kg, 0.1416 * 73.0, 1e-12);
  EXPECT_NEAR(m[0].com_m, 0.4095 * 0.4222, 1e-12);
  EXPECT_NEAR(m[0].inertia_com_kg_m2, 0.1416 * 73.0 * (0.329 * 0.4222) * (0.329 * 0.4222), 1e-12);
  EXPECT_NEAR(m[2].length_m, 0.2581, 1e-12);
  EXPECT_NEAR(m[2].mass_kg, 0.0137 * 73.0, 1e-12);
  const LegSegments f = leg_segments(1.735, 61.9, Sex::kFemale);
  EXPECT_NEAR(f[1].length_m, 0.4323, 1e-12);
  EXPECT_NEAR(f[1].mass_kg, 0.0481 * 61.9, 1e-12);
  // One leg is about 16 to 21 % of body mass in either table.
  for (const LegSegments* leg : {&m, &f}) {
    const double share = ((*leg)[0].mass_kg + (*leg)[1].mass_kg + (*leg)[2].mass_kg) / (leg == &m ? 73.0 : 61.9);
    EXPECT_GT(share, 0.16);
    EXPECT_LT(share, 0.22);
  }
}

TEST(LegAnthropometry, ScalesWithStatureAndMass) {
  const LegSegments a = leg_segments(1.60, 60.0, Sex::kFemale);
  const LegSegments b = leg_segments(1.92, 90.0, Sex::kFemale);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_NEAR(b[j].length_m / a[j].length_m, 1.92 / 1.60, 1e-12);
    EXPECT_NEAR(b[j].mass_kg / a[j].mass_kg, 1.5, 1e-12);
    // I ~ m L^2
    EXPECT_NEAR(b[j].inertia_com_kg_m2 / a[j].inertia_com_kg_m2, 1.5 * (1.2 * 1.2), 1e-9);
  }
}

// The leg as a chain of its own on the robot's joints (robot link lengths, the leg's masses).
RobotParams leg_alone(const RobotParams& robot, const LegSegments& leg, double scale) {
  RobotParams p = robot;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    p.links[j].mass_kg = scale * leg[j].mass_kg;
    p.links[j].com_m = leg[j].com_m;
    p.links[j].inertia_com_kg_m2 = scale * leg[j].inertia_com_kg_m2;
  }
  return p;
}

TEST(LegAnthropometry, AttachedLegAddsItsDynamicsToTheRobots) {
  testing::Random rnd(7);
  for (int k = 0; k < 50; ++k) {
    RobotParams robot = k == 0 ? RobotParams{} : rnd.params();
    const LegSegments leg = leg_segments(rnd.uniform(1.5, 1.95), rnd.uniform(45.0, 110.0),
                                         k % 2 == 0 ? Sex::kMale : Sex::kFemale);
    const double scale = rnd.uniform(0.5, 1.5);
    const RigidModel both(with_leg(robot, leg, scale));
    const RigidModel r(robot);
    const RigidModel l(leg_alone(robot, leg, scale));
    for (int s = 0; s < 20; ++s) {
      const Vec3 q = rnd.vec(-3.0, 3.0), qd = rnd.vec(-5.0, 5.0);
      EXPECT_LT((both.mass_matrix(q) - r.mass_matrix(q) - l.mass_matrix(q)).cwiseAbs().maxCoeff(), 1e-9);
      EXPECT_LT((both.coriolis_qd(q, qd) - r.coriolis_qd(q, qd) - l.coriolis_qd(q, qd)).cwiseAbs().maxCoeff(), 1e-8);
      EXPECT_LT((both.gravity(q) - r.gravity(q) - l.gravity(q)).cwiseAbs().maxCoeff(), 1e-9);
    }
  }
}

TEST(LegAnthropometry, ZeroScaleLeavesTheRobot) {
  const RobotParams robot{};
  const RobotParams p = with_leg(robot, leg_segments(1.75, 75.0, Sex::kMale), 0.0);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    EXPECT_EQ(p.links[j].mass_kg, robot.links[j].mass_kg);
    EXPECT_EQ(p.links[j].inertia_com_kg_m2, robot.links[j].inertia_com_kg_m2);
  }
}

}  // namespace
}  // namespace llrr::sim
