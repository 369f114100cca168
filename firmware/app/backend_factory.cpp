#include "firmware/app/backend_factory.h"

#include <cmath>

namespace llrr::firmware {

Backend make_backend(const BoardConfig& board, bool loop_on_wall_clock) {
  Backend b;
  if (board.backend.type == "plant") {
    hal::PlantHardwareConfig config = plant_hardware_config(board);
    // The session's drives are the plant's: they watch for commands as the real ones do. (The
    // drive emulator builds its plant from plant_hardware_config() too and runs its own
    // watchdog on the bus's commands, so the plant's stays off there.)
    config.command_timeout_ns = static_cast<hal::TimeNs>(std::llround(board.backend.plant.command_timeout_s * 1e9));
    auto plant = std::make_unique<hal::PlantHardware>(config);
    b.plant = plant.get();
    b.hardware = std::move(plant);
    return b;
  }
  b.hardware = make_robot_backend(board, loop_on_wall_clock);
  return b;
}

}  // namespace llrr::firmware
