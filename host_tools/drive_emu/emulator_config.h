#pragma once
// EmulatorConfig from a board file: the bus from its can.yaml (backend.socketcan.can), the
// plant from its robot, supply, encoders, current sensor and backend.plant section (the same
// mapping the in-process plant backend uses, world included), the period from loop.rate_hz.
// Not real-time; throws sim::yaml::ConfigError or firmware::BackendError with the file and key.
#include <array>
#include <optional>
#include <string>

#include "host_tools/drive_emu/emulated_drives.h"

namespace llrr::tools {

// llrr-drive-emu's --world and --start-q-deg, applied to the board's backend.plant before the
// plant is built, exactly as llrr-firmware applies its own (firmware::apply_plant_options).
struct PlantOverrides {
  std::string world;  // empty: the board's backend.plant.world; else as given (relative to the cwd)
  std::optional<std::array<double, 3>> start_q_deg;  // model degrees, hip, knee, ankle
};

EmulatorConfig emulator_config_from_board(const std::string& board_path, const PlantOverrides& overrides = {});

// Where the board and the plant disagree on what the firmware will see: a world counts the
// motor encoders incrementally from power-up and mounts joint sensors, so the board must say
// encoders.absolute: false and have a joint_sensors section of the world's resolution (at most
// the wire's 14 bits); without a world the encoders are absolute and there are no joint
// sensors. One line per disagreement (empty: consistent).
std::vector<std::string> board_plant_mismatches(const std::string& board_path, const EmulatorConfig& config);

}  // namespace llrr::tools
