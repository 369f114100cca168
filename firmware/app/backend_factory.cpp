#include "firmware/app/backend_factory.h"

#include <cmath>
#include <numbers>

#if defined(LLRR_HAVE_SOCKETCAN)
#include "hal/socketcan/socketcan_hardware.h"
#endif

namespace llrr::firmware {

JointGeometry joint_geometry(const BoardConfig& board) {
  JointGeometry g;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const sim::DriveParams& d = board.robot.drives[j];
    g.counts_per_joint_rad[j] =
        static_cast<double>(board.encoders.counts_per_motor_rev) * d.gear_ratio / (2.0 * std::numbers::pi);
    g.motors[j] = MotorModel{d.resistance_Ohm, d.inductance_H, d.back_emf_V_s, d.gear_ratio};
  }
  return g;
}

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
  if (board.backend.type == "socketcan") {
#if defined(LLRR_HAVE_SOCKETCAN)
    // The section was kept unread by the board loader; the backend's own visitor checks it.
    sim::yaml::ConfigReader section = *board.backend.socketcan;
    hal::SocketcanConfig sc = hal::load_socketcan_config(section, board.loop.rate_hz);
    sc.arrival_times = loop_on_wall_clock;
    b.hardware = std::make_unique<hal::SocketcanHardware>(sc);
    return b;
#else
    throw BackendError(board.file + ": backend.type: socketcan: backend not built into this binary "
                       "(llrr-firmware is not linked with hal/socketcan yet); use a board with "
                       "backend.type: plant, e.g. boards/sim/board.yaml");
#endif
  }
  throw BackendError(board.file + ": backend.type: '" + board.backend.type + "' is not a known backend");
}

}  // namespace llrr::firmware
