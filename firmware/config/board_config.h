#pragma once
// The board file: everything that differs between targets (sim, vcan bench, the real
// controller) as plain data. Loaded and range-checked once, before a session, by one
// visitor; every error names the file, the key, the value and the allowed range, and
// unknown keys are refused. Angles are degrees in the file and radians here.
// Schema and an annotated example: firmware/README.md, boards/sim/board.yaml.
#include <array>
#include <cstdint>
#include <optional>
#include <string>

#include "firmware/control/controller_config.h"
#include "firmware/estimation/estimator_config.h"
#include "firmware/referencing/homing_config.h"
#include "firmware/safety/supervisor.h"
#include "sim/params/plant_options.h"
#include "sim/params/robot_params.h"
#include "sim/yaml/config_reader.h"

namespace llrr::firmware {

struct LoopConfig {
  double rate_hz = 1000.0;
  bool realtime = false;   // pace with the monotonic clock (default for real hardware)
  int fifo_priority = 80;  // SCHED_FIFO priority on the real clock; 0: leave the scheduler
  int cpu = -1;            // CPU to pin the loop to on the real clock; -1: don't
};

// The simulated drives and plant behind backend.type: plant.
struct PlantBackendConfig {
  sim::PlantOptions options{};
  double enable_delay_s = 0.005;
  double drive_trip_current_A = 18.0;
  // The drives' command watchdog (hal/can_protocol/PROTOCOL.md: 5 ms there too); 0: off.
  double command_timeout_s = 0.005;
  std::string disabled_bridge = "brake";  // brake (shorted windings) | float (all switches open)
  double current_noise_A = 0.0;
  std::uint64_t noise_seed = 1;
  // Model angles the plant starts at, at rest; absent: the posture's anatomical neutral.
  // With a world, the centre of its random start range, or unused when it gives a pose.
  std::optional<std::array<double, 3>> initial_q_rad;
  // Not a board key: llrr-firmware --start-q-deg, overriding every other start pose.
  std::optional<std::array<double, 3>> start_q_rad;
  // backend.plant.world: the world file the plant simulates (boards/sim/worlds), resolved
  // against the board's folder; empty: no world (the plant is the board's robot alone).
  std::string world;
};

struct BackendConfig {
  std::string type = "plant";  // plant | socketcan
  PlantBackendConfig plant{};
  // backend.socketcan, unread: handed as-is to the SocketCAN backend's own loader, which
  // checks it (and calls finish()). Empty unless type == socketcan.
  std::optional<sim::yaml::ConfigReader> socketcan;
};

struct EncoderBoardConfig {
  std::int64_t counts_per_motor_rev = 4096;
  std::array<std::int32_t, 3> zero_offset_counts{};
  std::array<int, 3> direction{1, 1, 1};
  // true: the drive's counter is absolute (zero_offset_counts holds from power-up: a
  // multi-turn absolute encoder, or the plant backend without a world). false: incremental,
  // the counter starts wherever the joint is; the joints must be referenced first.
  bool absolute = false;
};

// joint_sensors: the joint-side absolute sensors (firmware/README.md, "Joint sensors").
struct JointSensorBoardConfig {
  std::array<int, 3> bits{14, 14, 14};
  std::array<std::int32_t, 3> zero_offset_counts{};  // raw reading at model angle 0
  std::array<int, 3> direction{1, 1, 1};
  double backlash_rad = 0.0;    // of the gearbox, at the joint
  double tolerance_rad = 0.0;   // cross-check: |joint sensor - motor-derived angle| allowed
  double lost_timeout_s = 0.02; // no fresh ok sample for this long: the sensor is lost
  double reference_timeout_s = 0.1;  // every joint must have reported within this at the start
};

// max_session_s: the longest session (exercise, or --duration) the board accepts; the default
// fits a long therapy session, the ceiling bounds what one session can record (README.md).
inline constexpr double kDefaultMaxSession_s = 4.0 * 3600.0;
inline constexpr double kMaxSessionCeiling_s = 24.0 * 3600.0;

// Ceilings on the safety parameters: a board whose value lies beyond one is refused, naming
// file, key, value and ceiling. Each one's rationale is in firmware/README.md ("Ceilings on
// the safety parameters"); the current and torque ceilings depend on the drive and are
// computed (current_max_A below the stall current supply_V / R, torque_max_Nm at most the
// torque of current_max_A).
struct SafetyCeilings {
  static constexpr double kVelocityMax_deg_s = 250.0;
  static constexpr double kTrackingErrorMax_deg = 10.0;
  static constexpr double kTrackingCorridor_deg = 40.0;  // the tracking limit at 0 % guidance
  static constexpr double kEncoderJumpMax_deg = 10.0;
  static constexpr double kSoftToHardGap_deg = 15.0;    // each side, soft limit to hard limit
  static constexpr double kHardSpan_deg = 180.0;        // hard_max - hard_min
  static constexpr double kFrozenEncoderWindow_s = 0.1;  // frozen_encoder_cycles / rate_hz
  static constexpr double kFrozenMinRefSpeed_deg_s = 20.0;
  static constexpr double kStaleTimeout_ms = 20.0;
  static constexpr double kEnableTimeout_ms = 1000.0;
  static constexpr double kStopTime_s = 1.0;
  static constexpr double kConsecutiveOverrunsWindow_s = 0.1;  // max_consecutive_overruns / rate_hz
  static constexpr double kJointSensorTolerance_deg = 5.0;
  static constexpr double kJointSensorLostTimeout_ms = 100.0;
  static constexpr double kWindingLimit_C = 180.0;
};

// session_end: how a session ends (firmware/safety/README.md, "Ending a session"): a slow
// move to the rest pose, then the lowering (the holding torque ramped to zero while the drives
// brake), and only then the drives off.
struct SessionEndBoardConfig {
  // Model angles (rad), inside the soft limits (checked on load, and again with the patient's
  // range). Absent: the posture's default (firmware/config/rest_pose.h).
  std::optional<std::array<double, 3>> rest_pose_rad;
  double speed_rad_s = 10.0 * 3.14159265358979323846 / 180.0;  // the rest move's mean speed
  double lower_time_s = 1.0;                                    // the holding torque's ramp
  // Not a board key: false disables straight from the hold (tests show what that does).
  bool enabled = true;
};

struct BoardConfig {
  std::string file;        // path as given
  std::string board;       // board name
  std::string robot_file;  // resolved path of the robot description
  sim::RobotParams robot{};
  std::string posture = "supine";
  double supply_V = 24.0;
  double max_session_s = kDefaultMaxSession_s;
  LoopConfig loop{};
  BackendConfig backend{};
  EncoderBoardConfig encoders{};
  // Absent: the board has no joint sensors (then the encoders must be absolute, or homed).
  std::optional<JointSensorBoardConfig> joint_sensors;
  // No patient is attached (commissioning, a bench, the plant without a patient): the
  // controller's model is the robot alone, --patient is refused, --home is allowed.
  bool commissioning = false;
  // Absent: the board cannot be homed against its end stops (firmware/README.md, "Referencing").
  std::optional<HomingBoardConfig> homing;
  double current_resolution_A = 0.01;
  EstimatorConfig estimator{};  // geometry filled from encoders + robot
  SafetyLimits limits{};
  // Not a board key: false plans every controlled stop nominally, whatever the limits (the
  // stop before it knew them; tests show what that does).
  bool limit_aware_stop = true;
  SessionEndBoardConfig session_end{};
  ControllerConfig controller{};  // controller.type selects it; supply_V is the board's
  std::size_t telemetry_ring_capacity = 8192;
};

// Non-real-time. Throws sim::yaml::ConfigError (file, key, value, range).
BoardConfig load_board_config(const std::string& path);
// The visitor behind it; `base_dir` resolves the relative robot file.
void visit_board_config(sim::yaml::ConfigReader& r, const std::string& base_dir, BoardConfig& config);

// The smallest cross-check tolerance that cannot trip on a healthy joint: backlash, one
// count of the joint sensor and one motor-encoder count at the joint, each twice (the
// referencing sample's quantisation and the compared sample's).
double joint_sensor_tolerance_floor_rad(const JointSensorBoardConfig& s, std::size_t joint,
                                        std::int64_t counts_per_motor_rev, double gear_ratio) noexcept;

// The stall current of joint j's drive at the board's supply: supply_V / R. A current limit at
// or above it can only trip in a braking transient, never while the joint is held or blocked.
double stall_current_A(const BoardConfig& board, std::size_t joint) noexcept;

}  // namespace llrr::firmware
