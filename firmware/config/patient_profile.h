#pragma once
// The patient profile (boards/patients/*.yaml, `llrr-firmware --patient FILE`): who is strapped
// in, set by the therapist. Body height, mass and sex give the leg the controller's model
// carries (sim/anthropometry, de Leva 1996: the same table the simulated world uses); the
// range of motion and the speed caps tighten the board's soft and velocity limits, never
// widen them. Anatomical degrees in the file (hip flexion +, knee flexion +, ankle
// dorsiflexion +), SI here. Schema and ranges: firmware/README.md, "Patient profile".
#include <array>
#include <optional>
#include <string>

#include "firmware/config/board_config.h"
#include "sim/anthropometry/leg_anthropometry.h"
#include "sim/params/robot_params.h"

namespace llrr::firmware {

struct JointRange {
  double min_rad = 0.0;
  double max_rad = 0.0;
};

struct PatientProfile {
  std::string file;  // path as given
  std::string name;
  double height_m = 1.75;
  double mass_kg = 75.0;
  sim::Sex sex = sim::Sex::kMale;
  std::string side = "right";  // left | right: the leg in the robot
  std::array<JointRange, 3> rom_rad{};           // anatomical
  std::array<double, 3> velocity_max_rad_s{};    // speed caps
  // Optional caps the therapist sets (infinity: the board's): they lower the board's
  // limits.<joint>.torque_max_Nm / acceleration_max_deg_s2, never raise them.
  std::array<double, 3> torque_max_Nm{OutputCaps::kNone, OutputCaps::kNone, OutputCaps::kNone};
  std::array<double, 3> acceleration_max_rad_s2{OutputCaps::kNone, OutputCaps::kNone, OutputCaps::kNone};
  // Optional tracking_corridor_deg (infinity: the board's): lowers the board's limits.<joint>.
  // tracking_corridor_deg, the tracking-error limit at 0 % guidance; never raises it.
  std::array<double, 3> tracking_corridor_rad{OutputCaps::kNone, OutputCaps::kNone, OutputCaps::kNone};
  // rest_pose_deg.<posture>: where this patient's session ends in that posture (anatomical;
  // indexed supine, seated, standing as Posture::Kind), overriding the board's
  // session_end.rest_pose_deg; it must lie inside the soft limits with this patient's range.
  std::array<std::optional<std::array<double, 3>>, 3> rest_pose_anatomical_rad{};
};

// Plausibility bounds of the file's values (firmware/README.md gives their sources).
struct PatientBounds {
  static constexpr double kHeightMin_m = 1.2, kHeightMax_m = 2.2;
  static constexpr double kMassMin_kg = 30.0, kMassMax_kg = 200.0;
  static constexpr double kVelocityCapMin_deg_s = 1.0, kVelocityCapMax_deg_s = 250.0;
  static constexpr double kTorqueCapMin_Nm = 0.1, kTorqueCapMax_Nm = 1000.0;
  static constexpr double kAccelerationCapMin_deg_s2 = 1.0, kAccelerationCapMax_deg_s2 = 100000.0;
};

// Non-real-time. Throws sim::yaml::ConfigError (FILE:LINE:COL: key = value: reason).
PatientProfile load_patient_profile(const std::string& path);

// The default profile, used when no --patient is given: boards/patients/reference.yaml,
// built into the binary (so a board works wherever it lives). Its PatientProfile::file is
// kReferencePatientFile.
PatientProfile reference_patient_profile();
extern const char* const kReferencePatientFile;
const char* reference_patient_yaml();  // the built-in text (tests compare it with the file)

// The controller's model: the board's robot with the profile's leg attached (none when the
// board is commissioning: no patient). Never the world's parameters.
sim::RobotParams controller_model(const BoardConfig& board, const PatientProfile* patient);

// Tightens the board's soft limits to the profile's range of motion (mapped to model angles
// through the board's posture), its velocity limits to the speed caps and its torque and
// acceleration caps and its tracking corridors to the profile's (the lower of the two; never
// raised). Returns the refusal (naming the joint, the value and the hard limits) when the
// range lies outside the board's hard limits or leaves no room inside its soft limits; the board is then unchanged.
std::optional<std::string> apply_patient_limits(const PatientProfile& patient, BoardConfig& board);

}  // namespace llrr::firmware
