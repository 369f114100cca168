#include "firmware/app/backend_factory.h"

#include <cmath>
#include <numbers>

#include "firmware/exercise/posture.h"
#include "sim/world/world_yaml.h"
#if defined(LLRR_HAVE_SOCKETCAN)
#include "hal/socketcan/socketcan_hardware.h"
#endif

namespace llrr::firmware {

void apply_plant_options(const std::string& world, const std::optional<std::array<double, 3>>& start_q_deg,
                         PlantBackendConfig& plant) {
  if (!world.empty()) plant.world = world;
  if (start_q_deg) {
    constexpr double kRad = std::numbers::pi / 180.0;
    plant.start_q_rad = std::array<double, 3>{(*start_q_deg)[0] * kRad, (*start_q_deg)[1] * kRad, (*start_q_deg)[2] * kRad};
  }
}

hal::PlantHardwareConfig plant_hardware_config(const BoardConfig& board) {
  const PlantBackendConfig& p = board.backend.plant;
  hal::PlantHardwareConfig c;
  c.robot = board.robot;
  c.options = p.options;
  c.supply_V = board.supply_V;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    c.encoders[j].counts_per_motor_rev = board.encoders.counts_per_motor_rev;
    c.encoders[j].zero_offset_counts = board.encoders.zero_offset_counts[j];
    c.encoders[j].direction = board.encoders.direction[j];
    c.encoders[j].gear_ratio = board.robot.drives[j].gear_ratio;
  }
  c.current_resolution_A = board.current_resolution_A;
  c.current_noise_A = p.current_noise_A;
  c.noise_seed = p.noise_seed;
  c.enable_delay_ns = static_cast<hal::TimeNs>(std::llround(p.enable_delay_s * 1e9));
  c.drive_trip_current_A = p.drive_trip_current_A;
  c.brake_when_disabled = p.disabled_bridge == "brake";
  if (p.initial_q_rad) {
    for (std::size_t j = 0; j < hal::kJointCount; ++j) c.initial_q_rad[static_cast<Eigen::Index>(j)] = (*p.initial_q_rad)[j];
  } else {
    const auto posture = Posture::from_name(board.posture);
    c.initial_q_rad = posture ? posture->to_model_rad(Vec3::Zero()) : Vec3::Zero();
  }
  if (!p.world.empty()) {
    try {
      c.world = std::make_shared<const sim::World>(sim::load_world(p.world));
    } catch (const std::exception& e) {
      throw BackendError("world file '" + p.world + "' refused: " + e.what());
    }
  }
  if (p.start_q_rad) c.start_q_rad = sim::Vec3((*p.start_q_rad)[0], (*p.start_q_rad)[1], (*p.start_q_rad)[2]);
  return c;
}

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
