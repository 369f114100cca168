#pragma once
// Data passed between estimation, reference generation, control and safety, once per cycle.
#include <array>

#include "sim/dynamics/rigid_model.h"

namespace llrr::firmware {

using Vec3 = llrr::sim::Vec3;
using Mat3 = llrr::sim::Mat3;

// Estimated joint state (joint side, model angles: see firmware/exercise/posture.h).
// Signs are the model's: the estimator applies each drive's mounting direction.
struct JointState {
  Vec3 q_rad = Vec3::Zero();
  Vec3 qd_rad_s = Vec3::Zero();
  Vec3 current_A = Vec3::Zero();   // measured motor currents
  Vec3 torque_Nm = Vec3::Zero();   // Kg Km i: the drive's torque at the joint
  // The joint had no fresh sample this cycle: q is a constant-velocity prediction and the
  // current is the last one. The supervisor turns too many of these into kStaleFeedback.
  std::array<bool, 3> predicted{};
};

// Desired motion at one instant, model joint angles.
struct Reference {
  Vec3 q_rad = Vec3::Zero();
  Vec3 qd_rad_s = Vec3::Zero();
  Vec3 qdd_rad_s2 = Vec3::Zero();
};

// Voltages are in the model's sign convention (positive drives +q); whoever writes the duty
// multiplies by the drive's mounting direction, as the estimator does on the way in.
struct ControlOutput {
  Vec3 voltage_V = Vec3::Zero();   // motor terminal voltages, within +-supply and the torque caps
  std::array<bool, 3> saturated{}; // the saturation (and so anti-windup) was active
  std::array<bool, 3> torque_capped{};  // of which: the joint's torque cap (output_stage.h)
  // An input (state, reference or dt) was NaN/Inf: voltages are 0 and no internal state was
  // updated. The supervisor must turn this into FaultCode::kNonFiniteOutput.
  bool non_finite = false;
};

}  // namespace llrr::firmware
