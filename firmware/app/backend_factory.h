#pragma once
// Board file -> hal::RobotHardware. The one place that knows the backends; the loop and the
// controller only ever see the hal::RobotHardware interface. Not real-time.
#include <memory>

#include "firmware/config/backend_error.h"
#include "firmware/config/board_config.h"
#include "firmware/plant_backend/plant_backend.h"
#include "firmware/safety/supervisor.h"
#include "hal/plant/plant_hardware.h"
#include "hal/robot_hardware.h"

namespace llrr::firmware {

struct Backend {
  std::unique_ptr<hal::RobotHardware> hardware;
  // Set when the backend is the in-process plant: its fault-injection and patient hooks.
  hal::PlantHardware* plant = nullptr;
};

// What the supervisor needs of the drive train: encoder counts per joint radian, and the
// motor model behind the frozen-encoder back-EMF cross-check.
JointGeometry joint_geometry(const BoardConfig& board);

// backend.type plant -> PlantHardware; socketcan -> the SocketCAN backend when this binary
// was built with it, else BackendError "backend not built". start() is not called.
// `loop_on_wall_clock`: the session runs on the monotonic clock (--realtime), so received
// frames' arrival times can be put on the loop's clock (the SocketCAN sample times).
Backend make_backend(const BoardConfig& board, bool loop_on_wall_clock = false);

}  // namespace llrr::firmware
