#pragma once
// Position, rate and acceleration at one instant, for one joint or three. Frame-agnostic:
// the same types carry anatomical angles and model joint angles (see exercise/posture.h).
#include "firmware/control/control_types.h"

namespace llrr::firmware {

struct Sample1 {
  double pos = 0.0;
  double vel = 0.0;
  double acc = 0.0;
};

struct Sample3 {
  Vec3 pos = Vec3::Zero();
  Vec3 vel = Vec3::Zero();
  Vec3 acc = Vec3::Zero();
};

inline void set_joint(Sample3& s, std::size_t j, const Sample1& v) noexcept {
  s.pos[j] = v.pos;
  s.vel[j] = v.vel;
  s.acc[j] = v.acc;
}

inline Sample1 joint_of(const Sample3& s, std::size_t j) noexcept { return {s.pos[j], s.vel[j], s.acc[j]}; }

inline Reference to_reference(const Sample3& s) noexcept {
  Reference r;
  r.q_rad = s.pos;
  r.qd_rad_s = s.vel;
  r.qdd_rad_s2 = s.acc;
  return r;
}

inline Sample3 to_sample(const Reference& r) noexcept { return {r.q_rad, r.qd_rad_s, r.qdd_rad_s2}; }

}  // namespace llrr::firmware
