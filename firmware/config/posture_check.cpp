#include "firmware/config/posture_check.h"

#include <cstdio>
#include <numbers>
#include <string>

#include "firmware/config/board_config.h"
#include "firmware/exercise/posture.h"

namespace llrr::firmware {
namespace {

using sim::yaml::ConfigReader;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr const char* kJointKeys[] = {"hip", "knee", "ankle"};
// Each joint's two anatomical directions: + (flexion, flexion, dorsiflexion) and -.
constexpr const char* kPlus[] = {"hip flexion", "knee flexion", "ankle dorsiflexion"};
constexpr const char* kMinus[] = {"hip extension", "knee past straight", "ankle plantarflexion"};
constexpr double kRomPlus_deg[] = {HumanRom::kHipFlexion_deg, HumanRom::kKneeFlexion_deg,
                                   HumanRom::kAnkleDorsiflexion_deg};
constexpr double kRomMinus_deg[] = {HumanRom::kHipExtension_deg, HumanRom::kKneePastStraight_deg,
                                    HumanRom::kAnklePlantarflexion_deg};
constexpr const char* kRomSource = "the widest normal value of the range-of-motion table (firmware/README.md, "
                                   "\"Posture consistency\": Merck, VA-style, AAOS 1965, CDC Soucie 2011)";

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

std::string deg_text(double rad) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", rad / kDeg);
  return b;
}

// The posture's neutral in anatomical angles: where the leg is when strapped in.
Vec3 neutral_anatomical_rad(const Posture& p) {
  if (p.kind() == Posture::Kind::kSeated) return Vec3(90.0 * kDeg, 90.0 * kDeg, 0.0);
  return Vec3::Zero();
}

}  // namespace

void check_posture_consistency(ConfigReader limits, ConfigReader session_end, const BoardConfig& board) {
  const std::optional<Posture> posture = Posture::from_name(board.posture);
  if (!posture) return;  // the loader's choice() has refused it already
  const Vec3 neutral_q = posture->to_model_rad(neutral_anatomical_rad(*posture));
  const Vec3& sign = posture->jacobian_diagonal();

  for (std::size_t j = 0; j < 3; ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    const JointSafetyLimits& l = board.limits.joints[j];
    ConfigReader r = limits.child(kJointKeys[j]);
    // Which soft limit key holds the anatomical + end (knee flexion is a negative model angle).
    const bool plus_is_max = sign[e] > 0.0;
    const char* plus_key = plus_is_max ? "soft_max_deg" : "soft_min_deg";
    const char* minus_key = plus_is_max ? "soft_min_deg" : "soft_max_deg";
    const double plus_q = plus_is_max ? l.soft_max_rad : l.soft_min_rad;
    const double minus_q = plus_is_max ? l.soft_min_rad : l.soft_max_rad;

    const double nq = neutral_q[e];
    if (nq < l.soft_min_rad || nq > l.soft_max_rad) {
      const char* key = nq < l.soft_min_rad ? "soft_min_deg" : "soft_max_deg";
      r.fail(key, deg_text(nq < l.soft_min_rad ? l.soft_min_rad : l.soft_max_rad),
             std::string("the ").append(board.posture).append(" posture's neutral (model angle ")
                 .append(deg_text(nq)).append(" deg) lies outside the soft limits: the leg could not be held "
                                              "where it is strapped in"));
    }
    if (board.commissioning) continue;  // no patient attached: the robot alone

    const Vec3 a_plus = posture->to_anatomical_rad(Vec3::Constant(plus_q));
    const Vec3 a_minus = posture->to_anatomical_rad(Vec3::Constant(minus_q));
    if (a_plus[e] / kDeg > kRomPlus_deg[j] + 1e-9) {
      r.fail(plus_key, deg_text(plus_q),
             std::string("is ").append(fmt(a_plus[e] / kDeg)).append(" deg of ").append(kPlus[j]).append(" (")
                 .append(board.posture).append("), beyond ").append(fmt(kRomPlus_deg[j])).append(" deg, ")
                 .append(kRomSource));
    }
    if (-a_minus[e] / kDeg > kRomMinus_deg[j] + 1e-9) {
      r.fail(minus_key, deg_text(minus_q),
             std::string("is ").append(fmt(-a_minus[e] / kDeg)).append(" deg of ").append(kMinus[j]).append(" (")
                 .append(board.posture).append("), beyond ").append(fmt(kRomMinus_deg[j])).append(" deg, ")
                 .append(kRomSource));
    }
  }
  if (!board.commissioning &&
      (posture->kind() == Posture::Kind::kStanding || posture->kind() == Posture::Kind::kSeated)) {
    // The shank hangs: a relaxed foot sinks into plantarflexion once its drive lets go.
    const double hang_q = posture->to_model_rad(Vec3(0.0, 0.0, -HumanRom::kAnklePassiveHang_deg * kDeg))[2];
    const JointSafetyLimits& l = board.limits.joints[2];
    if (l.hard_min_rad > hang_q + 1e-9) {
      limits.child("ankle").fail(
          "hard_min_deg", deg_text(l.hard_min_rad),
          std::string("does not contain the relaxed foot's passive hang (model angle ").append(deg_text(hang_q))
              .append(" deg: ").append(fmt(HumanRom::kAnklePassiveHang_deg))
              .append(" deg of plantarflexion, the adult men's mean passive range, CDC Soucie 2011): once its "
                      "drive lets go the foot sinks past the hard limit onto the end stop"));
    }
    if (posture->kind() == Posture::Kind::kStanding) {
      // Hanging: hip and knee at their anatomical zero.
      const Vec3 hanging = posture->to_model_rad(Vec3::Zero());
      for (std::size_t j = 0; j < 2; ++j) {
        const auto e = static_cast<Eigen::Index>(j);
        const JointSafetyLimits& lj = board.limits.joints[j];
        if (hanging[e] < lj.hard_min_rad || hanging[e] > lj.hard_max_rad) {
          const bool low = hanging[e] < lj.hard_min_rad;
          limits.child(kJointKeys[j]).fail(
              low ? "hard_min_deg" : "hard_max_deg", deg_text(low ? lj.hard_min_rad : lj.hard_max_rad),
              std::string("does not contain the hanging leg (model angle ").append(deg_text(hanging[e]))
                  .append(" deg), where the leg goes once the drives let go"));
        }
      }
    }
  }
  if (board.session_end.rest_pose_rad) {
    const std::array<double, 3>& q = *board.session_end.rest_pose_rad;
    for (std::size_t j = 0; j < 3; ++j) {
      const JointSafetyLimits& l = board.limits.joints[j];
      if (q[j] < l.soft_min_rad || q[j] > l.soft_max_rad) {
        char b[256];
        std::snprintf(b, sizeof b, "the %s's rest angle %.4g deg lies outside its soft limits [%.4g, %.4g] deg",
                      kJointKeys[j], q[j] / kDeg, l.soft_min_rad / kDeg, l.soft_max_rad / kDeg);
        session_end.fail("rest_pose_deg", "[" + deg_text(q[0]) + ", " + deg_text(q[1]) + ", " + deg_text(q[2]) + "]",
                         b);
      }
    }
  }
}

}  // namespace llrr::firmware
