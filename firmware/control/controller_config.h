#pragma once
// All controller settings of a board: the `controller:` section of its board file.
// Non-real-time loading; the structs themselves are plain data.
#include <string>

#include "firmware/control/computed_torque_config.h"
#include "firmware/control/impedance_config.h"
#include "firmware/control/output_stage.h"
#include "firmware/control/pid_config.h"

namespace llrr::sim::yaml {
class ConfigReader;
}

namespace llrr::firmware {

struct ControllerConfig {
  std::string type = "computed-torque";  // pid | computed-torque | impedance
  double supply_V = 24.0;                // output clamp +-supply_V, every controller
  // Per-joint torque and acceleration caps, every controller (output_stage.h). Not read from
  // the controller: section: the board loader fills them from limits.<joint>.
  OutputCaps caps;
  PidConfig pid;
  ComputedTorqueConfig computed_torque;
  ImpedanceConfig impedance;
};

// Non-real-time: loads `reader` (the `controller:` map) into `config`, range-checking every
// key; absent keys keep their defaults; unknown keys are errors. Keys: README.md.
// Throws llrr::sim::yaml::ConfigError naming file, key, value and the allowed range.
void visit_controller_config(llrr::sim::yaml::ConfigReader& reader, ControllerConfig& config);

}  // namespace llrr::firmware
