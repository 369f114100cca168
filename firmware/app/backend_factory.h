#pragma once
// Board file -> hal::RobotHardware for llrr-firmware and the tests: the simulated plant
// (hal::PlantHardware) or the robot's own backend (robot_backend.h). The loop and the
// controller only ever see the hal::RobotHardware interface. Not real-time.
#include <memory>

#include "firmware/app/robot_backend.h"
#include "firmware/config/board_config.h"
#include "firmware/plant_backend/plant_backend.h"
#include "hal/plant/plant_hardware.h"
#include "hal/robot_hardware.h"

namespace llrr::firmware {

struct Backend {
  std::unique_ptr<hal::RobotHardware> hardware;
  // Set when the backend is the in-process plant: its fault-injection and patient hooks.
  hal::PlantHardware* plant = nullptr;
};

// backend.type plant -> PlantHardware; anything else -> make_robot_backend() (robot_backend.h).
// start() is not called.
Backend make_backend(const BoardConfig& board, bool loop_on_wall_clock = false);

}  // namespace llrr::firmware
