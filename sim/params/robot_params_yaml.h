#pragma once
// Loading RobotParams from YAML (schema in sim/README.md). Not real-time. Every value is
// range-checked; errors name the file, the key path, the value and the allowed range.
#include <string>

#include "sim/params/robot_params.h"
#include "sim/yaml/config_reader.h"

namespace llrr::sim {

// Reads a robot description file. Keys that are absent keep the Table 2 defaults; unknown
// keys are refused. Throws llrr::sim::yaml::ConfigError.
RobotParams load_robot_params(const std::string& path);

// Reads the robot keys (links, drives, gravity_m_s2, stiction_velocity_band_rad_s) of the
// map `r` into `params`, checking every nested section completely. It does not call
// r.finish(): the caller owns `r` and calls finish() once it has read its own keys too
// (a board file that embeds a robot section: `auto robot = board.child("robot");
// visit_robot_params(robot, p); robot.finish();`).
void visit_robot_params(yaml::ConfigReader& r, RobotParams& params);

}  // namespace llrr::sim
