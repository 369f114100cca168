#include "firmware/plant_backend/plant_backend.h"

#include <cmath>
#include <exception>
#include <memory>
#include <numbers>
#include <stdexcept>

#include "firmware/exercise/posture.h"
#include "sim/cli/number_text.h"
#include "sim/world/world_yaml.h"

namespace llrr::firmware {

void apply_plant_options(const std::string& world, const std::optional<std::array<double, 3>>& start_q_deg,
                         PlantBackendConfig& plant) {
  if (!world.empty()) plant.world = world;
  if (start_q_deg) {
    constexpr double kRad = std::numbers::pi / 180.0;
    plant.start_q_rad = std::array<double, 3>{(*start_q_deg)[0] * kRad, (*start_q_deg)[1] * kRad, (*start_q_deg)[2] * kRad};
  }
}

std::array<double, 3> parse_start_q_deg(const std::string& text) {
  constexpr const char* kForm = "H,K,A (model angles of hip, knee and ankle in degrees, each within +-360, e.g. -20,-30,90)";
  constexpr const char* kJointName[] = {"hip", "knee", "ankle"};
  auto bad = [&text, kForm](const std::string& what) {
    throw std::invalid_argument("--start-q-deg '" + text + "': " + what + "; expected " + kForm);
  };
  std::array<double, 3> q{};
  std::size_t begin = 0;
  for (std::size_t j = 0; j < 3; ++j) {
    const auto comma = text.find(',', begin);
    if ((j < 2) != (comma != std::string::npos)) bad("not three comma-separated angles");
    const std::string part = text.substr(begin, j < 2 ? comma - begin : std::string::npos);
    const std::string what = std::string(kJointName[j]) + " angle";
    // A whole-text finite number (sim/cli/number_text.h), else a refusal saying which it is not.
    const cli::ParsedNumber n = cli::parse_number_text(part);
    if (n.status != cli::NumberStatus::kFinite) bad(what + " " + cli::number_problem(part, n));
    q[j] = n.value;
    if (std::fabs(q[j]) > 360.0) bad(what + " '" + part + "' is not within +-360 deg");
    begin = comma + 1;
  }
  return q;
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

}  // namespace llrr::firmware
