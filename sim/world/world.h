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

namespace llrr::sim {

// A stiff spring-damper beyond each hard limit: a runaway ends somewhere physical.
struct EndStopParams {
  bool present = true;
  double min_rad = 0.0;  // contact below this angle
  double max_rad = 0.0;  // contact above this angle
  double stiffness_Nm_rad = 3000.0;
  double damping_Nm_s_rad = 30.0;  // only while in contact, never pulls the joint in
};

// First-order winding temperature: C dT/dt = i^2 R(T) - (T - T_amb) / R_th, tau = R_th C.
struct ThermalParams {
  double ambient_C = 25.0;
  double initial_C = 25.0;
  double thermal_resistance_K_W = 4.0;  // winding to ambient
  double time_constant_s = 600.0;       // winding to ambient
  double resistance_ref_C = 25.0;       // temperature at which the drive's resistance_Ohm holds
  double copper_alpha_per_K = 0.0039;   // copper: R rises 0.39 % per kelvin
};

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

// The patient's leg and behaviour (what the world does; the firmware has its own profile).
struct PassiveJointParams {
  // Passive stiffness rising steeply towards the ends of the patient's range of motion
  // (double-exponential in the manner of Riener and Edrich 1999), plus viscous damping.
  double rom_min_rad = -3.0;
  double rom_max_rad = 3.0;
  double edge_torque_Nm = 2.0;    // torque at the ROM end
  double edge_width_rad = 0.087;  // it grows e-fold per this angle beyond the end
  double damping_Nm_s_rad = 0.1;
};

struct SpasticityParams {
  bool present = false;
  double threshold_rad_s = 1.0;  // a catch starts above this stretch speed
  double gain_Nm_s_rad = 3.0;    // velocity-dependent resistance while caught
  double catch_torque_max_Nm = 15.0;
  double release_s = 0.3;        // the catch releases after this time below threshold
};

struct PatientWorld {
  bool present = true;
  double height_m = 1.75;
  double mass_kg = 75.0;
  Sex sex = Sex::kMale;
  double leg_mass_scale = 1.0;  // heavy / light leg worlds
  std::array<PassiveJointParams, kJointCount> passive{};
  std::array<SpasticityParams, kJointCount> spasticity{};
  // Scripted voluntary effort is loaded by the world loader (sim/world/) into its own type.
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
