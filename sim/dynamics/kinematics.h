#pragma once
// Forward kinematics of the planar chain in the base frame (x horizontal, y up), for
// plotting, energy bookkeeping and tests. Allocation-free.
#include <Eigen/Core>
#include <array>

#include "sim/dynamics/rigid_model.h"
#include "sim/params/robot_params.h"

namespace llrr::sim {

using Vec2 = Eigen::Matrix<double, 2, 1>;

struct LegPoints {
  // Hip (the base origin), knee, ankle and toe (distal end of the foot), m.
  std::array<Vec2, kJointCount + 1> joints_m{};
  // Centre of mass of thigh, shank and foot, m.
  std::array<Vec2, kJointCount> com_m{};
};

LegPoints forward_kinematics(const RobotParams& params, const Vec3& q_rad) noexcept;

}  // namespace llrr::sim
