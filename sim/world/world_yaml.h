#pragma once
// Loading a world file (boards/sim/worlds/*.yaml; schema in sim/README.md, "World files").
// Strict, like every configuration file of the project: every key is checked, unknown keys
// are refused, errors read "FILE:LINE:COL: key.path = value: reason". Not real-time.
#include <string>

#include "sim/world/world.h"

namespace llrr::sim {

// Reads the world and the robot description it names (relative to the world file). Throws
// llrr::sim::yaml::ConfigError.
World load_world(const std::string& path);

}  // namespace llrr::sim
