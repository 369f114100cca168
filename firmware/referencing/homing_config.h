#pragma once
// The board's `homing:` section: end-stop homing of incremental encoders on a board without
// joint sensors (firmware/README.md, "Referencing"). Per joint: which mechanical stop to home
// against, where it is (model angle, from the robot's mechanical drawing), how to approach it
// and when contact counts, and the protections of the run. Angles are degrees in the file
// and radians here.
#include <array>
#include <string>

namespace llrr::sim::yaml {
class ConfigReader;
}  // namespace llrr::sim::yaml

namespace llrr::firmware {

struct SafetyLimits;

struct HomingJointConfig {
  bool at_max = false;          // stop: max (true) | min (false)
  double stop_rad = 0.0;        // the stop's face, model angle
  double approach_rad_s = 5.0 * 0.017453292519943295;
  double current_threshold_A = 0.0;  // |current| pushing into the stop, joint stopped: contact
  double current_cap_A = 0.0;        // the command never asks for more
  double hold_s = 0.05;              // contact must last this long
  double backoff_rad = 3.0 * 0.017453292519943295;
  double travel_max_rad = 0.0;       // from the joint's position when homing starts
  double timeout_s = 0.0;            // the joint's whole homing (clear, approach, back off)
  double velocity_max_rad_s = 0.0;   // |qd| beyond: a runaway
};

struct HomingBoardConfig {
  std::array<HomingJointConfig, 3> joints{};
};

// Reads `homing:` (ConfigReader of that section) once the board's limits are known: every
// value range-checked, the stop must lie at or beyond the hard limit on its side, the
// threshold below the cap, the cap at most the joint's current_max_A. Throws ConfigError.
void visit_homing_config(sim::yaml::ConfigReader r, const SafetyLimits& limits, HomingBoardConfig& c);

}  // namespace llrr::firmware
