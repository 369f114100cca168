#include "host_tools/drive_emu/emulator_config.h"

#include <cmath>

#include "firmware/config/board_config.h"
#include "firmware/plant_backend/plant_backend.h"

namespace llrr::tools {

EmulatorConfig emulator_config_from_board(const std::string& board_path, const PlantOverrides& overrides) {
  firmware::BoardConfig board = firmware::load_board_config(board_path);
  firmware::apply_plant_options(overrides.world, overrides.start_q_deg, board.backend.plant);
  EmulatorConfig c;
  c.can = hal::load_can_config(hal::resolve_can_config_path(board_path));
  c.plant = firmware::plant_hardware_config(board);
  c.rate_hz = board.loop.rate_hz;
  c.command_timeout_ns = static_cast<hal::TimeNs>(c.can.command_timeout_ms) * 1'000'000;
  return c;
}

std::vector<std::string> board_plant_mismatches(const std::string& board_path, const EmulatorConfig& config) {
  const firmware::BoardConfig board = firmware::load_board_config(board_path);
  std::vector<std::string> out;
  const std::string b = "board " + board.file;
  if (config.plant.world) {
    const std::string w = "world " + config.plant.world->path;
    if (board.encoders.absolute) {
      out.push_back(b + " says encoders.absolute: true, but the drives of " + w +
                    " count incrementally from power-up: the firmware would take their counts for the pose");
    }
    bool mounted = false;
    for (const sim::JointSensorParams& s : config.plant.world->joint_sensors) mounted = mounted || s.present;
    // A world without sensors and a board without a joint_sensors section agree: such a robot
    // is referenced by homing against its end stops (--home, a commissioning board).
    if (!board.joint_sensors && mounted) {
      out.push_back(b + " has no joint_sensors section, but " + w +
                    " mounts joint sensors: the firmware would not read them, and with incremental encoders it "
                    "could reference the joints only by homing");
    }
    for (std::size_t j = 0; j < hal::kJointCount; ++j) {
      const sim::JointSensorParams& s = config.plant.world->joint_sensors[j];
      const std::string joint = hal::kJointNames[j];
      if (!s.present) {
        if (board.joint_sensors) out.push_back(w + " mounts no " + joint + " joint sensor, but " + b + " expects one");
        continue;
      }
      if (s.bits > hal::kJointSensorWireBits) {
        out.push_back(w + "'s " + joint + " joint sensor has " + std::to_string(s.bits) + " bits; the JOINT_SENSOR frame carries " +
                      std::to_string(hal::kJointSensorWireBits) + ": readings beyond are not sent");
      }
      if (board.joint_sensors && board.joint_sensors->bits[j] != s.bits) {
        out.push_back(b + " says joint_sensors.bits[" + std::to_string(j) + "] = " +
                      std::to_string(board.joint_sensors->bits[j]) + ", but " + w + "'s " + joint + " joint sensor has " +
                      std::to_string(s.bits) + ": the firmware would misread its angle");
      }
    }
  } else if (board.joint_sensors) {
    out.push_back(b + " has a joint_sensors section, but no world is simulated (no backend.plant.world, no --world): "
                      "the drives report no joint sensor, so the firmware will refuse to reference");
  }
  return out;
}

}  // namespace llrr::tools
