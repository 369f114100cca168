#include "sim/scenarios/scenario.h"

#include <numbers>

namespace llrr::sim {
namespace {

constexpr PlantOptions kBareDrives{.links = false, .gravity = false, .rotor_inertia = true,
                                   .friction = true, .motors = true, .dt_s = 1e-4};
constexpr PlantOptions kWholeRobotNoGravity{.links = true, .gravity = false, .rotor_inertia = true,
                                            .friction = true, .motors = true, .dt_s = 1e-4};
constexpr PlantOptions kWholeRobot{.links = true, .gravity = true, .rotor_inertia = true,
                                   .friction = true, .motors = true, .dt_s = 1e-4};
// Rigid links only: without friction, motor circuits and rotor inertia nothing dissipates
// or stores energy outside M, C, G, so total link energy must stay constant.
constexpr PlantOptions kPassiveLinks{.links = true, .gravity = true, .rotor_inertia = false,
                                     .friction = false, .motors = false, .dt_s = 1e-4};

constexpr ScenarioDefinition kScenarios[] = {
    {"paper-fig4", "three independent bare drives (no links, no gravity) from rest, step 10/5/3 V",
     kBareDrives, {0.0, 0.0, 0.0}, {10.0, 5.0, 3.0}, 2.0, false},
    {"paper-fig5-horizontal", "whole robot, gravity off, q0 = 0, 10 V on the hip motor only",
     kWholeRobotNoGravity, {0.0, 0.0, 0.0}, {10.0, 0.0, 0.0}, 2.0, false},
    {"paper-fig5-hanging", "whole robot, gravity on, q0 = (-pi/2, 0, 0), 10 V on the hip motor only",
     kWholeRobot, {-std::numbers::pi / 2.0, 0.0, 0.0}, {10.0, 0.0, 0.0}, 2.0, false},
    {"passive", "rigid links alone (gravity on; no friction, motors, rotor inertia) released from q0",
     kPassiveLinks, {0.3, -0.2, 0.1}, {0.0, 0.0, 0.0}, 5.0, true},
};

}  // namespace

std::span<const ScenarioDefinition> scenarios() noexcept { return kScenarios; }

const ScenarioDefinition* find_scenario(std::string_view name) noexcept {
  for (const auto& s : kScenarios) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

}  // namespace llrr::sim
