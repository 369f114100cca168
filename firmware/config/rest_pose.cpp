#include "firmware/config/rest_pose.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

#include "firmware/config/board_config.h"
#include "firmware/config/patient_profile.h"
#include "firmware/config/posture_check.h"
#include "firmware/exercise/posture.h"
#include "sim/dynamics/rigid_model.h"

namespace llrr::firmware {
namespace {
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr const char* kJointKeys[] = {"hip", "knee", "ankle"};
}  // namespace

Vec3 default_rest_pose_rad(const BoardConfig& board) {
  const std::optional<Posture> posture = Posture::from_name(board.posture);
  if (!posture) return Vec3::Zero();
  Vec3 a = Vec3::Zero();
  switch (posture->kind()) {
    case Posture::Kind::kStanding: a = Vec3(0.0, 3.0 * kDeg, -HumanRom::kAnklePassiveHang_deg * kDeg); break;
    case Posture::Kind::kSeated: a = Vec3(90.0 * kDeg, 90.0 * kDeg, -HumanRom::kAnklePassiveHang_deg * kDeg); break;
    case Posture::Kind::kSupine: break;
  }
  Vec3 q = posture->to_model_rad(a);
  for (std::size_t j = 0; j < 3; ++j) {
    const JointSafetyLimits& l = board.limits.joints[j];
    const auto e = static_cast<Eigen::Index>(j);
    const double margin = std::fmin(2.0 * kDeg, 0.25 * (l.soft_max_rad - l.soft_min_rad));
    q[e] = std::clamp(q[e], l.soft_min_rad + margin, l.soft_max_rad - margin);
  }
  return q;
}

std::optional<std::string> resolve_rest_pose(const BoardConfig& board, const PatientProfile* patient,
                                             const sim::RobotParams& model, Vec3& rest_rad) {
  const std::optional<Posture> posture = Posture::from_name(board.posture);
  if (!posture) return "unknown posture '" + board.posture + "'";
  std::string origin;
  const auto kind = static_cast<std::size_t>(posture->kind());
  if (patient != nullptr && patient->rest_pose_anatomical_rad[kind]) {
    const std::array<double, 3>& a = *patient->rest_pose_anatomical_rad[kind];
    rest_rad = posture->to_model_rad(Vec3(a[0], a[1], a[2]));
    origin = "patient profile " + patient->file + ": rest_pose_deg." + board.posture;
  } else if (board.session_end.rest_pose_rad) {
    const std::array<double, 3>& q = *board.session_end.rest_pose_rad;
    rest_rad = Vec3(q[0], q[1], q[2]);
    origin = "board file " + board.file + ": session_end.rest_pose_deg";
  } else {
    rest_rad = default_rest_pose_rad(board);
    origin = "board file " + board.file + ": the " + board.posture + " posture's default rest pose";
  }
  char b[512];
  for (std::size_t j = 0; j < 3; ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    const JointSafetyLimits& l = board.limits.joints[j];
    if (!(rest_rad[e] >= l.soft_min_rad && rest_rad[e] <= l.soft_max_rad)) {
      std::snprintf(b, sizeof b,
                    ": the %s at model angle %.4g deg lies outside its soft limits [%.4g, %.4g] deg (the patient's "
                    "range included): the session could not end there",
                    kJointKeys[j], rest_rad[e] / kDeg, l.soft_min_rad / kDeg, l.soft_max_rad / kDeg);
      return origin + b;
    }
  }
  // Reachable: the drives must carry the leg there until the lowering hands it over.
  const Vec3 g = sim::RigidModel(model).gravity(rest_rad);
  for (std::size_t j = 0; j < 3; ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    const sim::DriveParams& d = model.drives[j];
    const double per_amp = d.torque_constant_Nm_A * d.gear_ratio;
    const double cap = std::fmin(board.controller.caps.torque_max_Nm[j], board.limits.joints[j].current_max_A * per_amp);
    if (std::fabs(g[e]) > cap) {
      std::snprintf(b, sizeof b,
                    ": the %s would have to hold %.3g N m of gravity there, beyond its %.3g N m (torque cap, or "
                    "current_max_A x %.3g N m/A)",
                    kJointKeys[j], std::fabs(g[e]), cap, per_amp);
      return origin + b;
    }
  }
  return std::nullopt;
}

}  // namespace llrr::firmware
