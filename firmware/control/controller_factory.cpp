#include "firmware/control/controller_factory.h"

#include <stdexcept>

#include "firmware/control/computed_torque_controller.h"
#include "firmware/control/impedance_controller.h"
#include "firmware/control/pid_controller.h"

namespace llrr::firmware {

std::unique_ptr<JointController> make_controller(const std::string& name, const ControllerConfig& config,
                                                 const llrr::sim::RobotParams& params) {
  // The one output stage every controller goes through: supply, torque and acceleration caps.
  if (name == "pid") {
    return std::make_unique<PidController>(config.pid, OutputStage(config.supply_V, config.caps, DriveModel::from(params)));
  }
  if (name == "computed-torque") {
    return std::make_unique<ComputedTorqueController>(config.computed_torque, config.supply_V, params, config.caps);
  }
  if (name == "impedance") return std::make_unique<ImpedanceController>(config.impedance, config.supply_V, params, config.caps);
  throw std::invalid_argument("unknown controller \"" + name + "\": expected pid, computed-torque or impedance");
}

}  // namespace llrr::firmware
