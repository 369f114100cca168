// The closed-form rigid model against independent formulations: the D-H/RNEA and Jacobian
// forms in newton_euler.h, energy, finite differences and structural invariants.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <numbers>

#include "random_states.h"
#include "sim/dynamics/kinematics.h"
#include "sim/dynamics/newton_euler.h"
#include "sim/dynamics/rigid_model.h"
#include "sim/dynamics/spd_solve.h"

namespace llrr::sim {
namespace {

using testing::Random;
constexpr int kSamples = 500;
constexpr double kTol = 1e-9;

template <typename Derived>
double max_abs(const Eigen::MatrixBase<Derived>& m) {
  return m.cwiseAbs().maxCoeff();
}

TEST(RigidModel, MassMatrixSymmetricPositiveDefinite) {
  Random rnd(1);
  for (int k = 0; k < kSamples; ++k) {
    const RobotParams p = k % 2 == 0 ? RobotParams{} : rnd.params();
    const RigidModel model(p);
    const Mat3 M = model.mass_matrix(rnd.vec(-4.0, 4.0));
    EXPECT_EQ(M, M.transpose());
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(M);
    EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  }
}

void expect_matches_generic(const RobotParams& p, Random& rnd) {
  const RigidModel model(p);
  for (int k = 0; k < kSamples; ++k) {
    const Vec3 q = rnd.vec(-4.0, 4.0);
    const Vec3 qd = rnd.vec(-8.0, 8.0);
    RigidTerms t;
    model.compute(q, qd, t);
    EXPECT_LT(max_abs(t.M - generic::mass_matrix(p, q)), kTol);
    EXPECT_LT(max_abs(t.M - generic::mass_matrix_rnea(p, q)), kTol);
    EXPECT_LT(max_abs(t.C_qd - generic::coriolis_qd(p, q, qd)), kTol);
    EXPECT_LT(max_abs(t.G - generic::gravity(p, q)), kTol);
    // The separate accessors agree with compute().
    EXPECT_LT(max_abs(model.mass_matrix(q) - t.M), 1e-14);
    EXPECT_LT(max_abs(model.coriolis_qd(q, qd) - t.C_qd), 1e-14);
    EXPECT_LT(max_abs(model.gravity(q) - t.G), 1e-14);
    // Full inverse dynamics with an arbitrary acceleration.
    const Vec3 qdd = rnd.vec(-20.0, 20.0);
    const Eigen::Vector3d g(p.gravity_m_s2[0], p.gravity_m_s2[1], 0.0);
    EXPECT_LT(max_abs((t.M * qdd + t.C_qd + t.G - generic::inverse_dynamics(p, g, q, qd, qdd))), 1e-8);
    EXPECT_NEAR(model.kinetic_energy_J(q, qd), generic::kinetic_energy_J(p, q, qd), kTol);
  }
}

TEST(RigidModel, ClosedFormEqualsNewtonEulerDefaultParams) {
  Random rnd(2);
  expect_matches_generic(RobotParams{}, rnd);
}

TEST(RigidModel, ClosedFormEqualsNewtonEulerOtherGravityDirections) {
  Random rnd(3);
  for (const auto g : {std::array<double, 2>{9.81, 0.0}, std::array<double, 2>{-3.0, 4.0},
                       std::array<double, 2>{0.0, 9.81}}) {
    RobotParams p;
    p.gravity_m_s2 = g;
    expect_matches_generic(p, rnd);
  }
}

TEST(RigidModel, ClosedFormEqualsNewtonEulerRandomParams) {
  Random rnd(4);
  for (int k = 0; k < 20; ++k) expect_matches_generic(rnd.params(), rnd);
}

TEST(RigidModel, MassMatrixDotMinusTwoCIsSkewSymmetric) {
  Random rnd(5);
  for (int k = 0; k < kSamples; ++k) {
    const RigidModel model(k % 2 == 0 ? RobotParams{} : rnd.params());
    const Vec3 q = rnd.vec(-4.0, 4.0), qd = rnd.vec(-8.0, 8.0);
    const Mat3 S = model.mass_matrix_dot(q, qd) - 2.0 * model.coriolis_matrix(q, qd);
    EXPECT_LT(max_abs((S + S.transpose())), 1e-12);
    // The Christoffel matrix reproduces the closed-form velocity vector.
    EXPECT_LT(max_abs((model.coriolis_matrix(q, qd) * qd - model.coriolis_qd(q, qd))), kTol);
    // x^T (Mdot - 2C) x = 0 for any x, the property passivity-based controllers rely on.
    const Vec3 x = rnd.vec(-1.0, 1.0);
    EXPECT_NEAR(x.dot(S * x), 0.0, 1e-12);
  }
}

TEST(RigidModel, MassMatrixDotMatchesFiniteDifference) {
  Random rnd(6);
  const RigidModel model{RobotParams{}};
  for (int k = 0; k < kSamples; ++k) {
    const Vec3 q = rnd.vec(-4.0, 4.0), qd = rnd.vec(-3.0, 3.0);
    const double h = 1e-6;
    // Central difference along the trajectory q + t qd: error O(h^2 |qd|^3) ~ 1e-11.
    const Mat3 fd = (model.mass_matrix(q + h * qd) - model.mass_matrix(q - h * qd)) / (2.0 * h);
    EXPECT_LT(max_abs((fd - model.mass_matrix_dot(q, qd))), 1e-8);
  }
}

TEST(RigidModel, GravityIsGradientOfPotentialEnergy) {
  Random rnd(7);
  for (int k = 0; k < 100; ++k) {
    const RigidModel model(rnd.params());
    const Vec3 q = rnd.vec(-4.0, 4.0);
    Vec3 grad;
    const double h = 1e-6;
    for (Eigen::Index j = 0; j < 3; ++j) {
      grad[j] = (model.potential_energy_J(q + h * Vec3::Unit(j)) - model.potential_energy_J(q - h * Vec3::Unit(j))) /
                (2.0 * h);
    }
    EXPECT_LT(max_abs((grad - model.gravity(q))), 1e-7);
  }
}

TEST(RigidModel, PotentialEnergyFromKinematics) {
  Random rnd(8);
  for (int k = 0; k < 100; ++k) {
    const RobotParams p = rnd.params();
    const RigidModel model(p);
    const Vec3 q = rnd.vec(-4.0, 4.0);
    const LegPoints pts = forward_kinematics(p, q);
    const Vec2 g(p.gravity_m_s2[0], p.gravity_m_s2[1]);
    double V = 0.0;
    for (std::size_t i = 0; i < kJointCount; ++i) V -= p.links[i].mass_kg * g.dot(pts.com_m[i]);
    EXPECT_NEAR(model.potential_energy_J(q), V, 1e-12);
  }
}

TEST(RigidModel, ConventionsOfTheIssue) {
  const RobotParams p;
  const LegPoints flat = forward_kinematics(p, Vec3::Zero());
  // q = 0: leg stretched along +x of the base.
  EXPECT_NEAR(flat.joints_m[3].x(), 0.40 + 0.48 + 0.33, 1e-15);
  EXPECT_NEAR(flat.joints_m[3].y(), 0.0, 1e-15);
  const Vec3 hanging(-std::numbers::pi / 2.0, 0.0, 0.0);
  const LegPoints down = forward_kinematics(p, hanging);
  EXPECT_NEAR(down.joints_m[3].x(), 0.0, 1e-15);
  EXPECT_NEAR(down.joints_m[3].y(), -(0.40 + 0.48 + 0.33), 1e-15);
  // Hanging is the gravity equilibrium; horizontal carries the full static moments.
  const RigidModel model(p);
  EXPECT_LT(max_abs(model.gravity(hanging)), 1e-14);
  const Vec3 G0 = model.gravity(Vec3::Zero());
  const double g = 9.81;
  EXPECT_NEAR(G0[2], g * 0.25 * 0.165, 1e-12);
  EXPECT_NEAR(G0[1], g * (3.1 * 0.24 + 0.25 * (0.48 + 0.165)), 1e-12);
  EXPECT_NEAR(G0[0], g * (3.2 * 0.2 + 3.1 * (0.4 + 0.24) + 0.25 * (0.4 + 0.48 + 0.165)), 1e-12);
  // M33 is the foot's inertia about the ankle, m3 (a3^2 + l3^2 / 12), in every configuration
  // (the rod's own rotational inertia included).
  EXPECT_NEAR(model.mass_matrix(Vec3(0.3, 1.0, -2.0))(2, 2), 0.25 * (0.165 * 0.165 + 0.33 * 0.33 / 12.0), 1e-15);
}

TEST(SpdSolve, MatchesEigenLlt) {
  Random rnd(9);
  for (int k = 0; k < kSamples; ++k) {
    const RigidModel model(rnd.params());
    Mat3 M = model.mass_matrix(rnd.vec(-4.0, 4.0));
    if (k % 3 == 0) M.row(1).setZero(), M.col(1).setZero(), M(1, 1) = 1.0;  // as the stiction solver does
    const Vec3 b = rnd.vec(-10.0, 10.0);
    const Vec3 x = solve_spd3(M, b);
    EXPECT_LT(max_abs(x - M.llt().solve(b)), 1e-9 * std::max(1.0, max_abs(x)));
    EXPECT_LT(max_abs(M * x - b), 1e-12 * std::max(1.0, max_abs(b)));
  }
}

}  // namespace
}  // namespace llrr::sim
