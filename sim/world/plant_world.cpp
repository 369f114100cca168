#include "sim/world/plant_world.h"

#include <random>

namespace llrr::sim {

RobotParams plant_robot_params(const World& world) {
  const PatientWorld& p = world.patient;
  if (!p.present) return world.robot;
  return with_leg(world.robot, leg_segments(p.height_m, p.mass_kg, p.sex), p.leg_mass_scale);
}

PlantEnvironment environment_from(const World& world) {
  PlantEnvironment env;
  env.end_stops = world.end_stops;
  env.has_end_stops = false;
  for (const EndStopParams& s : world.end_stops) env.has_end_stops = env.has_end_stops || s.present;
  env.has_thermal = true;  // every motor of a world heats
  env.thermal = world.thermal;
  env.has_patient = world.patient.present;
  if (env.has_patient) {
    env.passive = world.patient.passive;
    env.spasticity = world.patient.spasticity;
    env.effort = world.patient.effort;
  }
  return env;
}

std::array<double, kJointCount> start_q_rad(const StartPose& start, const std::array<double, kJointCount>& neutral_rad) {
  std::array<double, kJointCount> q = start.given ? start.q_rad : neutral_rad;
  if (!start.random) return q;
  std::mt19937_64 rng(start.seed);
  for (double& v : q) {
    const double u = static_cast<double>(rng() >> 11) * 0x1.0p-53;  // [0, 1)
    v += (2.0 * u - 1.0) * start.range_rad;
  }
  return q;
}

}  // namespace llrr::sim
