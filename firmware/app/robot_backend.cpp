#include "firmware/app/robot_backend.h"

#include "hal/angle_counts.h"
#if defined(LLRR_HAVE_SOCKETCAN)
#include "hal/socketcan/socketcan_hardware.h"
#endif

namespace llrr::firmware {

JointGeometry joint_geometry(const BoardConfig& board) {
  JointGeometry g;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const sim::DriveParams& d = board.robot.drives[j];
    g.counts_per_joint_rad[j] =
        hal::encoder_counts_per_joint_rad(static_cast<double>(board.encoders.counts_per_motor_rev), d.gear_ratio);
    g.motors[j] = MotorModel{d.resistance_Ohm, d.inductance_H, d.back_emf_V_s, d.gear_ratio};
  }
  return g;
}

std::unique_ptr<hal::RobotHardware> make_robot_backend(const BoardConfig& board, bool loop_on_wall_clock) {
  if (board.backend.type == "socketcan") {
#if defined(LLRR_HAVE_SOCKETCAN)
    // The section was kept unread by the board loader; the backend's own visitor checks it.
    sim::yaml::ConfigReader section = *board.backend.socketcan;
    hal::SocketcanConfig sc = hal::load_socketcan_config(section, board.loop.rate_hz);
    sc.arrival_times = loop_on_wall_clock;
    return std::make_unique<hal::SocketcanHardware>(sc);
#else
    (void)loop_on_wall_clock;
    throw BackendError(board.file + ": backend.type: socketcan: backend not built into this binary "
                       "(hal/socketcan needs Linux); use a board with backend.type: plant, e.g. boards/sim/board.yaml");
#endif
  }
  throw BackendError(board.file + ": backend.type: '" + board.backend.type +
                     "': this program runs the robot's backend only (backend.type: socketcan)");
}

}  // namespace llrr::firmware
