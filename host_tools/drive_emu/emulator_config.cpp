#include "host_tools/drive_emu/emulator_config.h"

#include <cmath>

#include "firmware/app/backend_factory.h"
#include "firmware/config/board_config.h"

namespace llrr::tools {

EmulatorConfig emulator_config_from_board(const std::string& board_path) {
  const firmware::BoardConfig board = firmware::load_board_config(board_path);
  EmulatorConfig c;
  c.can = hal::load_can_config(hal::resolve_can_config_path(board_path));
  c.plant = firmware::plant_hardware_config(board);
  c.rate_hz = board.loop.rate_hz;
  c.command_timeout_ns = static_cast<hal::TimeNs>(c.can.command_timeout_ms) * 1'000'000;
  return c;
}

}  // namespace llrr::tools
