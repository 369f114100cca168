#include "sim/dynamics/kinematics.h"

#include <cmath>

namespace llrr::sim {

LegPoints forward_kinematics(const RobotParams& params, const Vec3& q_rad) noexcept {
  LegPoints p;
  p.joints_m[0] = Vec2::Zero();
  double phi = 0.0;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    phi += q_rad[static_cast<Eigen::Index>(i)];
    const Vec2 e(std::cos(phi), std::sin(phi));
    p.com_m[i] = p.joints_m[i] + params.links[i].com_m * e;
    p.joints_m[i + 1] = p.joints_m[i] + params.links[i].length_m * e;
  }
  return p;
}

}  // namespace llrr::sim
