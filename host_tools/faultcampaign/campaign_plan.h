#pragma once
// What one randomized fault session is, drawn from a seed: the llrr-firmware inputs
// (exercise, controller, world, start pose, patient behaviour, zero to two faults) and the
// exact command that runs it, so any session can be reproduced by hand. Not real-time.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace llrr::tools::faultcampaign {

// Every injection kind llrr-firmware knows (firmware/app/injection.h), as the campaign draws it.
enum class FaultKind {
  kEncoderJump,
  kEncoderFreeze,
  kDriveFault,
  kOvercurrent,
  kEstop,
  kOverruns,
  kStall,
  kJointSensorStuck,
  kJointSensorJump,
  kJointSensorNoise,
};
inline constexpr std::size_t kFaultKindCount = 10;
const char* fault_kind_name(FaultKind k) noexcept;

struct DrawnFault {
  FaultKind kind = FaultKind::kEstop;
  int joint = -1;        // -1: not joint-specific
  double t_s = 0.0;      // from the session start
  int count = 0;         // overruns: N cycles; stall: MS
  double value_deg = 0;  // joint-sensor jump / noise
  std::string spec;      // as passed to --inject
};

struct PatientStep {
  int joint = 0;
  double torque_Nm = 0.0;
  double t_s = 0.0;
  std::string spec;  // as passed to --patient-torque
};

// What the campaign may draw from: the board's own files, found when the campaign starts.
struct CampaignSpace {
  std::string firmware;  // llrr-firmware executable
  std::string board;     // board file
  std::vector<std::string> exercises;    // built-in names or files
  std::vector<std::string> controllers;  // pid, computed-torque, impedance
  std::vector<std::string> worlds;       // files; empty: the board's own world only
  std::vector<std::string> patients;     // files; "" = the board's default patient
  bool joint_sensors = false;            // the board has them (joint-sensor faults drawn)
  std::array<double, 3> start_centre_deg{};  // model angles the start pose is drawn around
  std::array<double, 3> start_min_deg{};     // ... and kept within (soft limits, narrowed)
  std::array<double, 3> start_max_deg{};
  double start_range_deg = 5.0;
  double duration_min_s = 2.0, duration_max_s = 6.0;
  double patient_torque_max_Nm = 8.0;
  int overruns_threshold = 5;            // the board's loop.max_consecutive_overruns
  double joint_sensor_tolerance_deg = 1.0;
  double observe_after_fault_s = 5.0;    // 0: llrr-firmware's default
};

struct SessionPlan {
  std::uint64_t seed = 0;
  std::string exercise;
  std::string controller;
  std::string world;    // "" = the board's
  std::string patient;  // "" = the board's default
  double guidance_percent = -1.0;  // impedance only; < 0: not given
  std::array<double, 3> start_q_deg{};
  double duration_s = 0.0;
  std::vector<PatientStep> patient_steps;  // zero or one
  std::vector<DrawnFault> faults;          // zero to two
  std::vector<std::string> argv;           // firmware and arguments, without --out
};

// Deterministic: the same space and seed give the same plan.
SessionPlan draw_session(const CampaignSpace& space, std::uint64_t seed);
// The seed of session `index` of a campaign seeded `campaign_seed` (SplitMix64).
std::uint64_t session_seed(std::uint64_t campaign_seed, std::uint64_t index) noexcept;
// argv with `--out DIR` appended, each word shell-quoted where needed: a copy-paste command.
std::string shell_command(const std::vector<std::string>& argv, const std::string& out_dir);

}  // namespace llrr::tools::faultcampaign
