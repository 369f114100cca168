#pragma once
// Board file -> hal::RobotHardware. The one place that knows the backends; the loop and the
// controller only ever see the hal::RobotHardware interface. Not real-time.
#include <array>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include "firmware/config/board_config.h"
#include "firmware/safety/supervisor.h"
#include "hal/plant/plant_hardware.h"
#include "hal/robot_hardware.h"

namespace llrr::firmware {

class BackendError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Backend {
  std::unique_ptr<hal::RobotHardware> hardware;
  // Set when the backend is the in-process plant: its fault-injection and patient hooks.
  hal::PlantHardware* plant = nullptr;
};

// llrr-firmware's --world (empty: keep the board's backend.plant.world) and --start-q-deg
// (model degrees) into the board's plant section, before anything is built.
void apply_plant_options(const std::string& world, const std::optional<std::array<double, 3>>& start_q_deg,
                         PlantBackendConfig& plant);

// The plant backend's settings from the board: robot, supply, encoders, current sensor and
// backend.plant (initial pose defaults to the posture's anatomical neutral), and the world
// it names, loaded here: a world file that cannot be loaded is a BackendError naming it.
hal::PlantHardwareConfig plant_hardware_config(const BoardConfig& board);

// What the supervisor needs of the drive train: encoder counts per joint radian, and the
// motor model behind the frozen-encoder back-EMF cross-check.
JointGeometry joint_geometry(const BoardConfig& board);

// backend.type plant -> PlantHardware; socketcan -> the SocketCAN backend when this binary
// was built with it, else BackendError "backend not built". start() is not called.
// `loop_on_wall_clock`: the session runs on the monotonic clock (--realtime), so received
// frames' arrival times can be put on the loop's clock (the SocketCAN sample times).
Backend make_backend(const BoardConfig& board, bool loop_on_wall_clock = false);

}  // namespace llrr::firmware
