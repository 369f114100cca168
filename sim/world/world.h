#pragma once
// The simulated world: what the plant backend and the drive emulator simulate, as opposed to
// what the controller believes (the board's robot description plus the patient profile).
// Loaded from a world file (boards/sim/worlds/*.yaml, schema in sim/README.md). Angles in
// the file are model angles in degrees, as in the board files; here everything is SI.
// The firmware never includes this header.
#include <array>
#include <cstdint>
#include <string>

#include "sim/anthropometry/leg_anthropometry.h"
#include "sim/params/robot_params.h"
#include "sim/plant/plant_environment.h"

namespace llrr::sim {

// Joint-side absolute sensor on the gearbox output. raw = zero_offset_counts +
// direction * round((q + offset_error) * 2^bits / 2pi) + noise, wrapped to [0, 2^bits).
struct JointSensorParams {
  bool present = true;
  int bits = 14;
  std::int32_t zero_offset_counts = 0;  // raw reading at model angle 0 (as mounted)
  int direction = 1;
  double offset_error_rad = 0.0;  // mounting error the board's calibration does not know
  double noise_rad = 0.0;         // standard deviation of additive Gaussian noise
  double period_s = 0.005;        // the drive samples and sends it at this period
};

struct PatientWorld {
  bool present = true;
  double height_m = 1.75;
  double mass_kg = 75.0;
  Sex sex = Sex::kMale;
  double leg_mass_scale = 1.0;  // heavy / light leg worlds
  std::array<PassiveJointParams, kJointCount> passive{};
  std::array<SpasticityParams, kJointCount> spasticity{};
  std::array<EffortScript, kJointCount> effort{};  // scripted voluntary effort
};

struct StartPose {
  // Either fixed (start_q_deg) or drawn uniformly within +-range of the posture's neutral.
  bool random = false;
  std::array<double, kJointCount> q_rad{0.0, 0.0, 0.0};
  std::uint64_t seed = 1;
  double range_rad = 0.0;
  bool given = false;  // false: the backend's default (the posture's anatomical neutral)
};

struct World {
  std::string path;       // the world file, for the session record
  std::string description;  // the file's `description`, for the session record
  std::string robot_file;   // the robot description it names, resolved against the world file
  RobotParams robot{};    // the robot's true links and drives, without the leg
  PatientWorld patient{};
  std::array<EndStopParams, kJointCount> end_stops{};
  std::array<ThermalParams, kJointCount> thermal{};
  std::array<JointSensorParams, kJointCount> joint_sensors{};
  // Incremental motor encoders: the drive's counter at power-up, wherever the joint is.
  std::array<std::int32_t, kJointCount> encoder_start_counts{0, 0, 0};
  StartPose start{};
  std::uint64_t noise_seed = 1;
};

}  // namespace llrr::sim
