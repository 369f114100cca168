#pragma once
// The rest pose a session ends in (firmware/safety/README.md, "Ending a session"), model
// angles: the patient profile's rest_pose_deg for the board's posture, else the board's
// session_end.rest_pose_deg, else the posture's default (below). Non-real-time.
#include <optional>
#include <string>

#include "firmware/control/control_types.h"
#include "sim/params/robot_params.h"

namespace llrr::firmware {

struct BoardConfig;
struct PatientProfile;

// The posture's default, anatomical: where the relaxed leg rests, each joint then moved 2 deg
// inside the soft limits. Standing: hanging (hip 0), the knee 3 deg flexed (off the end of its
// extension, where the tissue pushes it), the foot in its passive hang (54.6 deg of
// plantarflexion, or the soft limit). Seated: hip and knee 90, the foot as standing. Supine:
// the leg straight, the foot at 0.
Vec3 default_rest_pose_rad(const BoardConfig& board);

// The rest pose, or why the session is refused: outside the soft limits (`board`'s, the
// patient's range already applied), or a pose where the drives cannot hold the leg of `model`
// (its gravity torque beyond a joint's torque cap or current limit) before they lower it.
std::optional<std::string> resolve_rest_pose(const BoardConfig& board, const PatientProfile* patient,
                                             const sim::RobotParams& model, Vec3& rest_rad);

}  // namespace llrr::firmware
