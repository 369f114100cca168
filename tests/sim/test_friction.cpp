// The coupled stick/slip solver on its own: its answers must satisfy the equations of
// motion and the friction laws it claims, whatever the inputs.
#include <gtest/gtest.h>

#include <cmath>

#include "random_states.h"
#include "sim/drive/friction.h"
#include "sim/dynamics/rigid_model.h"

namespace llrr::sim {
namespace {

using testing::Random;

TEST(Friction, SingleJointHoldsBelowFsAndBreaksAbove) {
  const std::array<DriveParams, kJointCount> drives{};
  const Mat3 M = Vec3(0.02, 0.03, 0.04).asDiagonal();
  FrictionSolution s;
  solve_with_friction(M, Vec3(0.89, 0.0, -0.5), Vec3::Zero(), drives, 0.01, 0.01, s);
  EXPECT_EQ(s.held_mask, 0b111);
  EXPECT_EQ(s.qdd_rad_s2, Vec3::Zero());
  EXPECT_DOUBLE_EQ(s.friction_Nm[0], -0.89);
  EXPECT_DOUBLE_EQ(s.friction_Nm[2], 0.5);

  solve_with_friction(M, Vec3(0.91, 0.0, -1.5), Vec3::Zero(), drives, 0.01, 0.01, s);
  EXPECT_EQ(s.held_mask, 0b010);
  // Released joints feel kinetic friction Fc against the motion they start.
  EXPECT_DOUBLE_EQ(s.friction_Nm[0], -0.8);
  EXPECT_DOUBLE_EQ(s.friction_Nm[2], 0.8);
  EXPECT_NEAR(s.qdd_rad_s2[0], (0.91 - 0.8) / 0.02, 1e-12);
  EXPECT_NEAR(s.qdd_rad_s2[2], (-1.5 + 0.8) / 0.04, 1e-12);
}

TEST(Friction, OutsideTheBandCoulombPlusViscous) {
  const std::array<DriveParams, kJointCount> drives{};
  const Mat3 M = Vec3(0.02, 0.03, 0.04).asDiagonal();
  FrictionSolution s;
  const Vec3 qd(0.5, -2.0, 0.0101);
  solve_with_friction(M, Vec3(0.1, 0.2, 0.0), qd, drives, 0.01, 0.01, s);
  EXPECT_EQ(s.held_mask, 0);
  for (Eigen::Index j = 0; j < 3; ++j) {
    EXPECT_DOUBLE_EQ(s.friction_Nm[j], -(0.8 * std::copysign(1.0, qd[j]) + 1.2 * qd[j]));
  }
}

// Random coupled inertia, torques and in-band velocities: the solution satisfies
// M qdd = tau + f exactly, held joints stay within Fs and follow the relaxation, and a
// joint is released only if holding it would have needed more than Fs.
TEST(Friction, CoupledSolutionIsConsistent) {
  Random rnd(11);
  const std::array<DriveParams, kJointCount> drives{};
  const double band = 0.01, relax = 0.01;
  int released = 0, held = 0;
  for (int k = 0; k < 5000; ++k) {
    const RigidModel model(rnd.params());
    Mat3 M = model.mass_matrix(rnd.vec(-3.0, 3.0));
    M.diagonal() += Vec3::Constant(0.009025);
    const Vec3 tau = rnd.vec(-2.0, 2.0);
    Vec3 qd = rnd.vec(-0.02, 0.02);
    FrictionSolution s;
    solve_with_friction(M, tau, qd, drives, band, relax, s);
    EXPECT_LT((M * s.qdd_rad_s2 - tau - s.friction_Nm).cwiseAbs().maxCoeff(), 1e-12);
    for (Eigen::Index j = 0; j < 3; ++j) {
      const bool in_band = std::fabs(qd[j]) < band;
      if ((s.held_mask >> j) & 1u) {
        ++held;
        EXPECT_TRUE(in_band);
        EXPECT_LE(std::fabs(s.friction_Nm[j]), 0.9 + 1e-12);
        EXPECT_NEAR(s.qdd_rad_s2[j], -qd[j] / relax, 1e-9);
      } else if (in_band) {
        ++released;
        EXPECT_NEAR(std::fabs(s.friction_Nm[j] + 1.2 * qd[j]), 0.8, 1e-12);
      } else {
        EXPECT_NEAR(s.friction_Nm[j], -(0.8 * std::copysign(1.0, qd[j]) + 1.2 * qd[j]), 1e-12);
      }
    }
  }
  // Both branches were exercised.
  EXPECT_GT(held, 1000);
  EXPECT_GT(released, 1000);
}

}  // namespace
}  // namespace llrr::sim
