#pragma once
// The paper's open-loop simulation scenarios (Gam et al., section 3) plus the passive,
// energy-conserving release of the bare links. Each is plain data: which parts of the
// plant run, the initial state, the constant terminal voltages and a default duration.
#include <array>
#include <span>
#include <string_view>

#include "sim/params/robot_params.h"
#include "sim/plant/plant.h"

namespace llrr::sim {

struct ScenarioDefinition {
  std::string_view name;
  std::string_view description;  // one line, shown by `llrr-sim --help`
  PlantOptions options;          // options.dt_s is replaced by the run's step
  std::array<double, kJointCount> q0_rad;
  std::array<double, kJointCount> voltages_V;
  double duration_s;
  // Energy is conserved (no friction, no motors): the run reports its drift.
  bool conserves_energy;
};

// All scenarios, in the order `--help` lists them.
std::span<const ScenarioDefinition> scenarios() noexcept;
// nullptr when no scenario has that name.
const ScenarioDefinition* find_scenario(std::string_view name) noexcept;

}  // namespace llrr::sim
