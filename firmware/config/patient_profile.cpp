#include "firmware/config/patient_profile.h"

#include <algorithm>
#include <cstdio>
#include <numbers>

#include "firmware/exercise/posture.h"
#include "sim/yaml/config_reader.h"

namespace llrr::firmware {
namespace {

using sim::yaml::ConfigReader;
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr const char* kJointKeys[] = {"hip", "knee", "ankle"};

// Range of motion a profile may prescribe, anatomical degrees: the largest normal values of
// /work/shared/REFERENCES.md section 2 (Merck, VA, AAOS 1965, CDC 2011), rounded up to 5 deg:
// hip flexion 133.8 (CDC F 20-44) -> 135, hip extension 30 (VA) -> -30; knee flexion 141.9
// (CDC F) -> 145, knee past straight 10 (AAOS) -> -10; ankle dorsiflexion 20 (Merck, VA) ->
// 20, plantarflexion 62.1 (CDC F) -> 65.
struct RomCeiling {
  double min_deg, max_deg;
};
constexpr RomCeiling kRomCeiling[] = {{-30.0, 135.0}, {-10.0, 145.0}, {-65.0, 20.0}};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

void visit_joint(ConfigReader r, std::size_t j, PatientProfile& p) {
  ConfigReader rom = r.required_child("rom_deg");
  double lo = 0.0, hi = 0.0;
  rom.required_number("min", lo, kRomCeiling[j].min_deg, kRomCeiling[j].max_deg, "deg");
  rom.required_number("max", hi, kRomCeiling[j].min_deg, kRomCeiling[j].max_deg, "deg");
  if (!(hi > lo)) rom.fail("max", fmt(hi), std::string("must be above min (").append(fmt(lo)).append(" deg)"));
  rom.finish();
  p.rom_rad[j] = {lo * kDeg, hi * kDeg};
  double v = 0.0;
  r.required_number("velocity_max_deg_s", v, PatientBounds::kVelocityCapMin_deg_s,
                    PatientBounds::kVelocityCapMax_deg_s, "deg/s");
  p.velocity_max_rad_s[j] = v * kDeg;
  if (r.has("torque_max_Nm")) {
    r.required_number("torque_max_Nm", p.torque_max_Nm[j], PatientBounds::kTorqueCapMin_Nm,
                      PatientBounds::kTorqueCapMax_Nm, "N m");
  }
  if (r.has("tracking_corridor_deg")) {
    double c = 0.0;
    r.required_number("tracking_corridor_deg", c, 0.1, SafetyCeilings::kTrackingCorridor_deg, "deg");
    p.tracking_corridor_rad[j] = c * kDeg;
  }
  if (r.has("acceleration_max_deg_s2")) {
    double a = 0.0;
    r.required_number("acceleration_max_deg_s2", a, PatientBounds::kAccelerationCapMin_deg_s2,
                      PatientBounds::kAccelerationCapMax_deg_s2, "deg/s^2");
    p.acceleration_max_rad_s2[j] = a * kDeg;
  }
  r.finish();
}

// A copy of boards/patients/reference.yaml; edit the file and this text together
// (tests/firmware/test_patient_profile.cpp compares them).
constexpr const char* kReferenceYaml = R"yaml(# The reference patient: the default profile when llrr-firmware gets no --patient.
# An adult male of de Leva's (1996) reference stature and mass, rounded (1.741 m, 73.0 kg:
# /work/shared/REFERENCES.md section 1), the same as the simulated worlds' default patient,
# with a therapist's range of motion inside normal values (REFERENCES.md section 2: Merck,
# VA) that every shipped board can reach, and speed caps at the boards' own velocity limit.
# Schema: firmware/README.md, "Patient profile". Angles are ANATOMICAL degrees: hip
# flexion +, knee flexion +, ankle dorsiflexion + (plantarflexion -).
# The ankle's range reaches 50 deg of plantarflexion (Merck 0-50): standing or seated, the
# relaxed foot hangs near there whenever its drive lets go (the end of a session, a cut), and
# the session ends with the foot there (firmware/safety/README.md, "Ending a session").
name: reference
height_m: 1.75
mass_kg: 75
sex: male              # female | male: selects de Leva's segment table
side: right            # left | right: the leg strapped to the robot
hip:   {rom_deg: {min: -10, max: 90},  velocity_max_deg_s: 250}
knee:  {rom_deg: {min: -2,  max: 120}, velocity_max_deg_s: 250}
ankle: {rom_deg: {min: -50, max: 20},  velocity_max_deg_s: 250}
)yaml";

PatientProfile read_profile(ConfigReader r, const std::string& file) {
  PatientProfile p;
  p.file = file;
  r.text("name", p.name);
  r.required_number("height_m", p.height_m, PatientBounds::kHeightMin_m, PatientBounds::kHeightMax_m, "m");
  r.required_number("mass_kg", p.mass_kg, PatientBounds::kMassMin_kg, PatientBounds::kMassMax_kg, "kg");
  std::string sex = "male";
  r.choice("sex", sex, {"female", "male"});
  if (!r.has("sex")) r.fail("sex", "<missing>", "required: female or male (the segment table differs)");
  p.sex = sex == "female" ? sim::Sex::kFemale : sim::Sex::kMale;
  if (!r.has("side")) r.fail("side", "<missing>", "required: left or right");
  r.choice("side", p.side, {"left", "right"});
  for (std::size_t j = 0; j < 3; ++j) visit_joint(r.required_child(kJointKeys[j]), j, p);
  {
    ConfigReader rest = r.child("rest_pose_deg");
    const char* postures[] = {"supine", "seated", "standing"};  // Posture::Kind order
    for (std::size_t k = 0; k < 3; ++k) {
      if (!rest.has(postures[k])) continue;
      std::array<double, 3> deg{};
      rest.required_numbers(postures[k], deg, -180.0, 180.0, "deg");
      p.rest_pose_anatomical_rad[k] = std::array<double, 3>{deg[0] * kDeg, deg[1] * kDeg, deg[2] * kDeg};
    }
    rest.finish();
  }
  r.finish();
  return p;
}

}  // namespace

const char* const kReferencePatientFile = "boards/patients/reference.yaml (built in)";

const char* reference_patient_yaml() { return kReferenceYaml; }

PatientProfile load_patient_profile(const std::string& path) {
  return read_profile(ConfigReader::load_file(path), path);
}

PatientProfile reference_patient_profile() {
  return read_profile(ConfigReader::load_string(kReferenceYaml, kReferencePatientFile), kReferencePatientFile);
}

sim::RobotParams controller_model(const BoardConfig& board, const PatientProfile* patient) {
  if (board.commissioning || patient == nullptr) return board.robot;
  return sim::with_leg(board.robot, sim::leg_segments(patient->height_m, patient->mass_kg, patient->sex));
}

std::optional<std::string> apply_patient_limits(const PatientProfile& p, BoardConfig& board) {
  const auto posture = Posture::from_name(board.posture);
  if (!posture) return "unknown posture '" + board.posture + "'";
  const Vec3 lo = posture->to_model_rad(Vec3(p.rom_rad[0].min_rad, p.rom_rad[1].min_rad, p.rom_rad[2].min_rad));
  const Vec3 hi = posture->to_model_rad(Vec3(p.rom_rad[0].max_rad, p.rom_rad[1].max_rad, p.rom_rad[2].max_rad));
  SafetyLimits limits = board.limits;
  OutputCaps caps = board.controller.caps;
  for (std::size_t j = 0; j < 3; ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    // The posture's map may flip a joint (knee flexion is a negative model angle).
    const double qmin = std::min(lo[e], hi[e]), qmax = std::max(lo[e], hi[e]);
    JointSafetyLimits& l = limits.joints[j];
    const bool min_is_lo = lo[e] <= hi[e];
    const char* key_of_qmin = min_is_lo ? "min" : "max";
    const char* key_of_qmax = min_is_lo ? "max" : "min";
    const double a_of_qmin = min_is_lo ? p.rom_rad[j].min_rad : p.rom_rad[j].max_rad;
    const double a_of_qmax = min_is_lo ? p.rom_rad[j].max_rad : p.rom_rad[j].min_rad;
    auto refuse = [&](const char* key, double anatomical_rad, double model_rad, const char* why, double lo_rad,
                      double hi_rad) {
      char b[512];
      std::snprintf(b, sizeof b, "%s.rom_deg.%s = %g deg (model angle %g deg, %s) %s [%g, %g] deg", kJointKeys[j], key,
                    anatomical_rad / kDeg, model_rad / kDeg, board.posture.c_str(), why, lo_rad / kDeg, hi_rad / kDeg);
      return std::string("patient profile ").append(p.file).append(": ").append(b).append(" of ").append(board.file);
    };
    if (qmin < l.hard_min_rad) {
      return refuse(key_of_qmin, a_of_qmin, qmin, "lies outside the hard limits", l.hard_min_rad, l.hard_max_rad);
    }
    if (qmax > l.hard_max_rad) {
      return refuse(key_of_qmax, a_of_qmax, qmax, "lies outside the hard limits", l.hard_min_rad, l.hard_max_rad);
    }
    const double smin = std::max(l.soft_min_rad, qmin), smax = std::min(l.soft_max_rad, qmax);
    if (!(smin < smax)) {
      return refuse(key_of_qmin, a_of_qmin, qmin, "leaves no room inside the soft limits", l.soft_min_rad,
                    l.soft_max_rad);
    }
    l.soft_min_rad = smin;
    l.soft_max_rad = smax;
    l.velocity_max_rad_s = std::min(l.velocity_max_rad_s, p.velocity_max_rad_s[j]);
    caps.torque_max_Nm[j] = std::min(caps.torque_max_Nm[j], p.torque_max_Nm[j]);
    caps.acceleration_max_rad_s2[j] = std::min(caps.acceleration_max_rad_s2[j], p.acceleration_max_rad_s2[j]);
    // At or below the board's tracking_error_max the widening is off (tracking_limit_rad()).
    l.tracking_corridor_rad = std::min(l.tracking_corridor_rad, p.tracking_corridor_rad[j]);
  }
  board.limits = limits;
  board.controller.caps = caps;
  return std::nullopt;
}

}  // namespace llrr::firmware
