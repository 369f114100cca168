#pragma once
// What a Plant needs from a World: the robot with the patient's leg strapped on, and the
// environment (end stops, thermal, patient torques). The plant backend and the drive
// emulator build their plant as
//   Plant(plant_robot_params(world), options, environment_from(world))
#include <array>

#include "sim/plant/plant_environment.h"
#include "sim/world/world.h"

namespace llrr::sim {

// world.robot with the patient's leg attached (de Leva segments for the patient's height,
// mass and sex, scaled by leg_mass_scale); world.robot alone when no patient is present.
RobotParams plant_robot_params(const World& world);

PlantEnvironment environment_from(const World& world);

// The start pose: start_q_deg when given, else `neutral_rad` (the posture's anatomical
// neutral); with start_random, that centre plus a uniform draw in +-range_deg per joint from
// the seed (a 64-bit Mersenne twister mapped to [0, 1) by its top 53 bits: the same pose on
// every platform).
std::array<double, kJointCount> start_q_rad(const StartPose& start, const std::array<double, kJointCount>& neutral_rad);

}  // namespace llrr::sim
