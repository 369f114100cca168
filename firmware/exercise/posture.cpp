#include "firmware/exercise/posture.h"

#include <numbers>

namespace llrr::firmware {
namespace {
constexpr double kQuarterTurn = 0.5 * std::numbers::pi;
}  // namespace

// The sign pattern is the same in every posture: hip flexion turns the thigh counter-clockwise
// (forward/up), knee flexion turns the shank clockwise relative to the thigh (heel toward the
// buttock), dorsiflexion turns the foot counter-clockwise relative to the shank (toes toward
// the shin). Only where the thigh points at hip flexion 0 changes.
Posture::Posture(Kind kind, const Vec3& offset_rad) noexcept
    : kind_(kind), offset_rad_(offset_rad), sign_(1.0, -1.0, 1.0) {}

Posture Posture::supine() noexcept { return {Kind::kSupine, Vec3(0.0, 0.0, kQuarterTurn)}; }
Posture Posture::seated() noexcept { return {Kind::kSeated, Vec3(-kQuarterTurn, 0.0, kQuarterTurn)}; }
Posture Posture::standing() noexcept { return {Kind::kStanding, Vec3(-kQuarterTurn, 0.0, kQuarterTurn)}; }

std::optional<Posture> Posture::from_name(std::string_view name) noexcept {
  if (name == "supine") return supine();
  if (name == "seated") return seated();
  if (name == "standing") return standing();
  return std::nullopt;
}

Vec3 Posture::to_model_rad(const Vec3& anatomical_rad) const noexcept {
  return offset_rad_ + sign_.cwiseProduct(anatomical_rad);
}

Vec3 Posture::to_anatomical_rad(const Vec3& q_rad) const noexcept { return sign_.cwiseProduct(q_rad - offset_rad_); }

Sample3 Posture::to_model(const Sample3& a) const noexcept {
  return {to_model_rad(a.pos), sign_.cwiseProduct(a.vel), sign_.cwiseProduct(a.acc)};
}

Sample3 Posture::to_anatomical(const Sample3& m) const noexcept {
  return {to_anatomical_rad(m.pos), sign_.cwiseProduct(m.vel), sign_.cwiseProduct(m.acc)};
}

}  // namespace llrr::firmware
