#pragma once
// `llrr-sim dynamics`: the rigid-link terms M(q), C(q, qd) qd, G(q) as one JSON object.
#include <array>
#include <string>

#include "sim/params/robot_params.h"

namespace llrr::tools {

// {"M": [[..],[..],[..]], "C_qd": [..], "G": [..]} on one line, every number "%.17g" so it
// round-trips to the exact double (nlohmann's dump prints shortest round-trip instead).
std::string dynamics_json(const sim::RobotParams& params, const std::array<double, sim::kJointCount>& q_rad,
                          const std::array<double, sim::kJointCount>& qd_rad_s);

}  // namespace llrr::tools
