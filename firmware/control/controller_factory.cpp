#include "firmware/control/controller_factory.h"

#include <stdexcept>

#include "firmware/control/computed_torque_controller.h"
#include "firmware/control/impedance_controller.h"
#include "firmware/control/pid_controller.h"

namespace llrr::firmware {

std::unique_ptr<JointController> make_controller(const std::string& name, const ControllerConfig& config,
                                                 const llrr::sim::RobotParams& params) {
  if (name == "pid") return std::make_unique<PidController>(config.pid, config.supply_V);
  if (name == "computed-torque") {
    return std::make_unique<ComputedTorqueController>(config.computed_torque, config.supply_V, params);
  }
  if (name == "impedance") return std::make_unique<ImpedanceController>(config.impedance, config.supply_V, params);
  throw std::invalid_argument("unknown controller \"" + name + "\": expected pid, computed-torque or impedance");
}

}  // namespace llrr::firmware
