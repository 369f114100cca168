#pragma once
// How the patient lies or sits in the robot: the linear map between anatomical angles
// (hip flexion, knee flexion, ankle dorsiflexion; rad; zero = anatomical neutral) and the
// model's joint angles q (sim/ convention: q1 thigh from the base x axis, q2 knee and q3 ankle
// relative, counter-clockwise positive, gravity along -y). See README.md for the sketches.
//
//   q = offset + J a,   J = diag(+1, -1, +1) in every posture (the posture only moves the offset),
//   qd = J ad, qdd = J add, and back a = J (q - offset) since J is its own inverse.
#include <array>
#include <optional>
#include <string_view>

#include "firmware/trajectory/sample.h"

namespace llrr::firmware {

class Posture {
 public:
  enum class Kind { kSupine, kSeated, kStanding };
  static constexpr std::array<const char*, 3> kNames{"supine", "seated", "standing"};
  static constexpr const char* kNameList = "supine, seated, standing";

  static Posture supine() noexcept;    // q = (hip, -knee, 90 deg + ankle)
  static Posture seated() noexcept;    // q = (hip - 90 deg, -knee, 90 deg + ankle)
  static Posture standing() noexcept;  // same map as seated (trunk upright); other typical limits
  static std::optional<Posture> from_name(std::string_view name) noexcept;

  Kind kind() const noexcept { return kind_; }
  const char* name() const noexcept { return kNames[static_cast<std::size_t>(kind_)]; }

  Vec3 to_model_rad(const Vec3& anatomical_rad) const noexcept;
  Vec3 to_anatomical_rad(const Vec3& q_rad) const noexcept;
  // Positions, rates and accelerations together (rates map through J only).
  Sample3 to_model(const Sample3& anatomical) const noexcept;
  Sample3 to_anatomical(const Sample3& model) const noexcept;

  const Vec3& offset_rad() const noexcept { return offset_rad_; }
  const Vec3& jacobian_diagonal() const noexcept { return sign_; }  // dq / da, each +1 or -1

 private:
  Posture(Kind kind, const Vec3& offset_rad) noexcept;
  Kind kind_;
  Vec3 offset_rad_;
  Vec3 sign_;
};

}  // namespace llrr::firmware
