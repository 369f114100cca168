#pragma once
// Board file -> the robot's backend (SocketCAN), and what the supervisor needs of the drive
// train. The loop and the controller only ever see the hal::RobotHardware interface; any
// other backend (the simulated plant) comes from a session extension (session_extension.h).
// Not real-time.
#include <memory>

#include "firmware/config/backend_error.h"
#include "firmware/config/board_config.h"
#include "firmware/safety/supervisor.h"
#include "hal/robot_hardware.h"

namespace llrr::firmware {

// What the supervisor needs of the drive train: encoder counts per joint radian, and the
// motor model behind the frozen-encoder back-EMF cross-check.
JointGeometry joint_geometry(const BoardConfig& board);

// backend.type socketcan -> the SocketCAN backend when this binary was built with it, else
// BackendError "backend not built"; any other type is a BackendError naming the board file
// and the key. start() is not called. `loop_on_wall_clock`: the session runs on the
// monotonic clock (--realtime), so received frames' arrival times can be put on the loop's
// clock (the SocketCAN sample times).
std::unique_ptr<hal::RobotHardware> make_robot_backend(const BoardConfig& board, bool loop_on_wall_clock = false);

}  // namespace llrr::firmware
