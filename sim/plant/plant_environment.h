#pragma once
// What the plant simulates around the robot besides its links and drives: mechanical end
// stops, the winding temperature of each motor, and the patient's passive, spastic and
// voluntary joint torques (the patient's segment masses are in the RobotParams the plant is
// built from: with_leg()). Default-constructed = none of it, today's plant exactly.
// Built from a world file by environment_from() (sim/world/plant_world.h).
#include <array>

#include "sim/drive/winding_thermal.h"
#include "sim/params/robot_params.h"
#include "sim/patient/effort_script.h"
#include "sim/patient/passive_torque.h"
#include "sim/patient/spasticity.h"
#include "sim/plant/end_stop.h"

namespace llrr::sim {

struct PlantEnvironment {
  bool has_end_stops = false;  // per joint: end_stops[j].present
  std::array<EndStopParams, kJointCount> end_stops{};
  // Off: constant resistance, temperature stays at its initial value.
  bool has_thermal = false;
  std::array<ThermalParams, kJointCount> thermal{};
  bool has_patient = false;  // passive torque (always, with a patient), spasticity, effort
  std::array<PassiveJointParams, kJointCount> passive{};
  std::array<SpasticityParams, kJointCount> spasticity{};
  std::array<EffortScript, kJointCount> effort{};
};

}  // namespace llrr::sim
