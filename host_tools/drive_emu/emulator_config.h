#pragma once
// EmulatorConfig from a board file: the bus from its can.yaml (backend.socketcan.can), the
// plant from its robot, supply, encoders, current sensor and backend.plant section (the same
// mapping the in-process plant backend uses), the period from loop.rate_hz. Not real-time;
// throws sim::yaml::ConfigError or firmware::BackendError with the file and key.
#include <string>

#include "host_tools/drive_emu/emulated_drives.h"

namespace llrr::tools {

EmulatorConfig emulator_config_from_board(const std::string& board_path);

}  // namespace llrr::tools
