#pragma once
// Data passed between estimation, reference generation, control and safety, once per cycle.
#include "sim/dynamics/rigid_model.h"

namespace llrr::firmware {

using Vec3 = llrr::sim::Vec3;
using Mat3 = llrr::sim::Mat3;

// Estimated joint state (joint side, model angles: see firmware/exercise/posture.h).
struct JointState {
  Vec3 q_rad = Vec3::Zero();
  Vec3 qd_rad_s = Vec3::Zero();
  Vec3 current_A = Vec3::Zero();   // measured motor currents
  Vec3 torque_Nm = Vec3::Zero();   // Kg Km i: the drive's torque at the joint
};

// Desired motion at one instant, model joint angles.
struct Reference {
  Vec3 q_rad = Vec3::Zero();
  Vec3 qd_rad_s = Vec3::Zero();
  Vec3 qdd_rad_s2 = Vec3::Zero();
};

struct ControlOutput {
  Vec3 voltage_V = Vec3::Zero();   // motor terminal voltages, saturated to +-supply
  std::array<bool, 3> saturated{}; // the saturation (and so anti-windup) was active
};

}  // namespace llrr::firmware
