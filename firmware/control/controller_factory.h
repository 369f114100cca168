#pragma once
// Builds a controller by name (non-real-time: allocates; call before the loop starts).
#include <memory>
#include <string>

#include "firmware/control/controller_config.h"
#include "firmware/control/joint_controller.h"
#include "sim/params/robot_params.h"

namespace llrr::firmware {

// name: "pid", "computed-torque" or "impedance". Throws std::invalid_argument naming the
// unknown name and the valid ones.
std::unique_ptr<JointController> make_controller(const std::string& name, const ControllerConfig& config,
                                                 const llrr::sim::RobotParams& params);

}  // namespace llrr::firmware
