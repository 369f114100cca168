#pragma once
// The simulated plant a board file describes (backend.type: plant), as hal::PlantHardwareConfig:
// the one mapping that the in-process plant backend of llrr-firmware and the drives of
// llrr-drive-emu are both built from, with the command-line overrides they share (--world,
// --start-q-deg). Its own library (llrr_plant_backend), above the firmware library and the
// plant: the firmware library never includes it. Not real-time.
#include <array>
#include <optional>
#include <string>

#include "firmware/config/backend_error.h"
#include "firmware/config/board_config.h"
#include "hal/plant/plant_hardware.h"

namespace llrr::firmware {

// --world (empty: keep the board's backend.plant.world) and --start-q-deg (model degrees)
// into the board's plant section, before anything is built.
void apply_plant_options(const std::string& world, const std::optional<std::array<double, 3>>& start_q_deg,
                         PlantBackendConfig& plant);

// --start-q-deg H,K,A: three finite model angles in degrees, each within +-360. Throws
// std::invalid_argument naming the option, the text, the angle at fault and the form.
std::array<double, 3> parse_start_q_deg(const std::string& text);

// The plant backend's settings from the board: robot, supply, encoders, current sensor and
// backend.plant (initial pose defaults to the posture's anatomical neutral), and the world
// it names, loaded here: a world file that cannot be loaded is a BackendError naming it.
hal::PlantHardwareConfig plant_hardware_config(const BoardConfig& board);

}  // namespace llrr::firmware
