// Posture maps: round trips, and the geometry each anatomical angle must produce.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "firmware/exercise/posture.h"

namespace llrr::firmware {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

// Absolute direction of each link in the base frame (sim/ convention: relative angles).
struct Directions {
  Eigen::Vector2d thigh, shank, foot;
};
Directions directions(const Vec3& q) {
  auto dir = [](double a) { return Eigen::Vector2d(std::cos(a), std::sin(a)); };
  return {dir(q[0]), dir(q[0] + q[1]), dir(q[0] + q[1] + q[2])};
}
double angle_between(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::acos(std::clamp(a.dot(b), -1.0, 1.0));
}

TEST(Posture, RoundTripsPositionsRatesAndAccelerations) {
  for (const Posture& p : {Posture::supine(), Posture::seated(), Posture::standing()}) {
    const Vec3 a(0.3, 1.1, -0.2);
    EXPECT_TRUE(p.to_anatomical_rad(p.to_model_rad(a)).isApprox(a, 1e-15)) << p.name();
    const Vec3 q(-0.7, -0.4, 1.9);
    EXPECT_TRUE(p.to_model_rad(p.to_anatomical_rad(q)).isApprox(q, 1e-15)) << p.name();
    Sample3 s{a, Vec3(1.0, 2.0, -3.0), Vec3(-4.0, 5.0, 6.0)};
    const Sample3 m = p.to_model(s);
    // Rates map through the Jacobian only: finite differences of the position map agree.
    const double h = 1e-7;
    const Vec3 dq = (p.to_model_rad(a + h * s.vel) - p.to_model_rad(a)) / h;
    EXPECT_TRUE(m.vel.isApprox(dq, 1e-6)) << p.name();
    EXPECT_TRUE(m.vel.isApprox(p.jacobian_diagonal().cwiseProduct(s.vel))) << p.name();
    const Sample3 back = p.to_anatomical(m);
    EXPECT_TRUE(back.pos.isApprox(s.pos) && back.vel.isApprox(s.vel) && back.acc.isApprox(s.acc)) << p.name();
    EXPECT_EQ(Posture::from_name(p.name())->kind(), p.kind());
  }
  EXPECT_FALSE(Posture::from_name("prone").has_value());
}

TEST(Posture, SupineGeometry) {
  const Posture p = Posture::supine();
  // Neutral: leg stretched along +x (lying on the back), foot perpendicular, toes up (+y).
  Directions d = directions(p.to_model_rad(Vec3::Zero()));
  EXPECT_NEAR(d.thigh.x(), 1.0, 1e-12);
  EXPECT_NEAR(d.shank.x(), 1.0, 1e-12);
  EXPECT_NEAR(d.foot.y(), 1.0, 1e-12);
  // Hip flexion raises the thigh.
  d = directions(p.to_model_rad(Vec3(30 * kDeg, 0, 0)));
  EXPECT_NEAR(std::atan2(d.thigh.y(), d.thigh.x()), 30 * kDeg, 1e-12);
  // Knee flexion: with the thigh raised 90 deg, 90 deg of knee flexion makes the shank
  // horizontal toward the feet (+x), not toward the head.
  d = directions(p.to_model_rad(Vec3(90 * kDeg, 90 * kDeg, 0)));
  EXPECT_NEAR(d.shank.x(), 1.0, 1e-12);
  // Dorsiflexion brings the toes toward the shin: the angle between the foot and the
  // proximal shank direction shrinks by the dorsiflexion angle.
  const Directions n = directions(p.to_model_rad(Vec3(0, 20 * kDeg, 0)));
  const Directions df = directions(p.to_model_rad(Vec3(0, 20 * kDeg, 15 * kDeg)));
  EXPECT_NEAR(angle_between(n.foot, -n.shank), 90 * kDeg, 1e-12);
  EXPECT_NEAR(angle_between(df.foot, -df.shank), 75 * kDeg, 1e-12);
}

TEST(Posture, SeatedAndStandingGeometry) {
  for (const Posture& p : {Posture::seated(), Posture::standing()}) {
    // Hip flexion 90: thigh horizontal forward; knee flexion 90: shank hanging (gravity -y);
    // ankle neutral: foot flat, forward.
    Directions d = directions(p.to_model_rad(Vec3(90 * kDeg, 90 * kDeg, 0)));
    EXPECT_NEAR(d.thigh.x(), 1.0, 1e-12) << p.name();
    EXPECT_NEAR(d.shank.y(), -1.0, 1e-12) << p.name();
    EXPECT_NEAR(d.foot.x(), 1.0, 1e-12) << p.name();
    // Everything neutral: the leg hangs, q = (-90 deg, 0, 90 deg).
    d = directions(p.to_model_rad(Vec3::Zero()));
    EXPECT_NEAR(d.thigh.y(), -1.0, 1e-12) << p.name();
    EXPECT_NEAR(d.shank.y(), -1.0, 1e-12) << p.name();
    // Knee flexion moves the foot backward (-x) from the hanging leg.
    d = directions(p.to_model_rad(Vec3(0, 30 * kDeg, 0)));
    EXPECT_LT(d.shank.x(), 0.0) << p.name();
  }
}

}  // namespace
}  // namespace llrr::firmware
