#include "sim/world/world_yaml.h"

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <sstream>
#include <vector>

#include "sim/params/robot_params_yaml.h"
#include "sim/yaml/config_reader.h"

namespace llrr::sim {
namespace {

using yaml::ConfigError;
using yaml::ConfigReader;

constexpr std::array<const char*, kJointCount> kJointKeys{"hip", "knee", "ankle"};
constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kHuge = std::numeric_limits<double>::max();
constexpr double kAngleMax_deg = 360.0;  // model angles: one revolution either way

std::string fmt(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

// A strictly positive number in (0, max]: ConfigReader's ranges are closed, so the open
// lower bound is checked here to say "(0, max]" honestly.
void positive(ConfigReader& r, const char* key, double& value, double max, const char* unit) {
  if (!r.has(key)) {
    r.number(key, value, 0.0, max, unit);  // marks the key visited; keeps the default
    return;
  }
  double v = value;
  r.number(key, v, -kHuge, kHuge, unit);
  if (!(v > 0.0) || v > max) {
    const std::string u = unit[0] != '\0' ? std::string(" ") + unit : std::string();
    r.fail(key, r.node()[key].Scalar(), "out of range, allowed (0, " + fmt(max) + "]" + u);
  }
  value = v;
}

// An angle in degrees in the file, radians in the struct.
void angle_deg(ConfigReader& r, const char* key, double& value_rad, double min_deg, double max_deg, bool required) {
  double d = value_rad / kDeg;
  if (required) {
    r.required_number(key, d, min_deg, max_deg, "deg");
  } else {
    r.number(key, d, min_deg, max_deg, "deg");
  }
  value_rad = d * kDeg;
}

void positive_deg(ConfigReader& r, const char* key, double& value_rad, double max_deg) {
  double d = value_rad / kDeg;
  positive(r, key, d, max_deg, "deg");
  value_rad = d * kDeg;
}

void ordered(const ConfigReader& r, const char* max_key, double min_rad, double max_rad, const char* min_key) {
  if (!(max_rad > min_rad)) {
    r.fail(max_key, fmt(max_rad / kDeg), std::string("must exceed ") + min_key + " = " + fmt(min_rad / kDeg) + " deg");
  }
}

// A joint-keyed section: `defaults` (when allowed) first applies to all three joints, then
// each joint's own map overrides single values. Returns which joints were named.
template <class T, class Visit>
std::array<bool, kJointCount> per_joint(ConfigReader& parent, const char* key, std::array<T, kJointCount>& out,
                                        bool allow_defaults, Visit visit) {
  std::array<bool, kJointCount> named{};
  ConfigReader section = parent.child(key);
  if (allow_defaults && section.has("defaults")) {
    T defaults = out[0];
    ConfigReader d = section.child("defaults");
    visit(d, defaults);
    d.finish();
    out.fill(defaults);
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    named[j] = section.has(kJointKeys[j]);
    if (!named[j]) continue;
    ConfigReader c = section.child(kJointKeys[j]);
    visit(c, out[j]);
    c.finish();
  }
  section.finish();
  return named;
}

// ---- robot ----

struct DriveScales {
  double resistance = 1.0;
  double back_emf = 1.0;
  double torque_constant = 1.0;
  double friction = 1.0;  // Fs, Fc and b together
};

void visit_scales(ConfigReader& r, DriveScales& s) {
  positive(r, "resistance_scale", s.resistance, 10.0, "");
  positive(r, "back_emf_scale", s.back_emf, 10.0, "");
  positive(r, "torque_constant_scale", s.torque_constant, 10.0, "");
  positive(r, "friction_scale", s.friction, 10.0, "");
}

void apply(const DriveScales& s, DriveParams& d) {
  d.resistance_Ohm *= s.resistance;
  d.back_emf_V_s *= s.back_emf;
  d.torque_constant_Nm_A *= s.torque_constant;
  d.static_friction_Nm *= s.friction;
  d.coulomb_friction_Nm *= s.friction;
  d.viscous_friction_Nm_s *= s.friction;
}

void visit_robot(ConfigReader& top, const std::filesystem::path& dir, World& w) {
  if (!top.has("robot")) top.fail("robot", "<missing>", "required key: the robot description file");
  std::string file;
  std::array<DriveScales, kJointCount> scales{};
  std::string where;  // of the file name, for the error if the robot file is refused
  if (top.node()["robot"].IsScalar()) {
    top.required_text("robot", file);
    where = top.where("robot");
  } else {
    ConfigReader r = top.child("robot");
    r.required_text("file", file);
    where = r.where("file");
    per_joint(r, "drives", scales, true, visit_scales);
    r.finish();
  }
  std::filesystem::path p(file);
  if (p.is_relative()) p = dir / p;
  w.robot_file = p.lexically_normal().string();
  try {
    w.robot = load_robot_params(w.robot_file);
  } catch (const ConfigError& e) {
    throw ConfigError(where + " = " + file + ": robot file '" + w.robot_file + "' refused: " + e.what());
  }
  for (std::size_t j = 0; j < kJointCount; ++j) apply(scales[j], w.robot.drives[j]);
}

// ---- patient ----

void visit_passive(ConfigReader& r, PassiveJointParams& p) {
  angle_deg(r, "rom_min_deg", p.rom_min_rad, -kAngleMax_deg, kAngleMax_deg, false);
  angle_deg(r, "rom_max_deg", p.rom_max_rad, -kAngleMax_deg, kAngleMax_deg, false);
  ordered(r, "rom_max_deg", p.rom_min_rad, p.rom_max_rad, "rom_min_deg");
  r.number("edge_torque_Nm", p.edge_torque_Nm, 0.0, 200.0, "N m");
  positive_deg(r, "edge_width_deg", p.edge_width_rad, 90.0);
  r.number("damping_Nm_s_rad", p.damping_Nm_s_rad, 0.0, 100.0, "N m s/rad");
}

void visit_spasticity(ConfigReader& r, SpasticityParams& s) {
  s.present = true;  // naming the joint makes it spastic; `present: false` keeps the numbers off
  r.boolean("present", s.present);
  double threshold_deg_s = s.threshold_rad_s / kDeg;
  positive(r, "threshold_deg_s", threshold_deg_s, 2000.0, "deg/s");
  s.threshold_rad_s = threshold_deg_s * kDeg;
  r.number("gain_Nm_s_rad", s.gain_Nm_s_rad, 0.0, 1000.0, "N m s/rad");
  r.number("catch_torque_max_Nm", s.catch_torque_max_Nm, 0.0, 200.0, "N m");
  positive(r, "release_s", s.release_s, 60.0, "s");
  std::string dir = s.stretch == StretchDirection::kBoth ? "both"
                    : s.stretch == StretchDirection::kIncreasing ? "increasing"
                                                                  : "decreasing";
  r.choice("stretch_direction", dir, {"both", "increasing", "decreasing"});
  s.stretch = dir == "both" ? StretchDirection::kBoth
              : dir == "increasing" ? StretchDirection::kIncreasing
                                    : StretchDirection::kDecreasing;
}

// Points of an effort curve: two lists of equal length, 1..kEffortMaxPoints.
void curve(ConfigReader& r, const char* x_key, const char* y_key, EffortCurve& c, double x_min, double x_max,
           const char* x_unit, double x_scale, bool strictly_increasing) {
  const bool has_x = r.has(x_key), has_y = r.has(y_key);
  if (!has_x && !has_y) return;
  if (!has_x) r.fail(x_key, "<missing>", std::string("required with ") + y_key);
  if (!has_y) r.fail(y_key, "<missing>", std::string("required with ") + x_key);
  std::vector<double> x, y;
  r.number_list(x_key, x, 1, kEffortMaxPoints, x_min, x_max, x_unit);
  r.number_list(y_key, y, 1, kEffortMaxPoints, -200.0, 200.0, "N m");
  if (x.size() != y.size()) {
    r.fail(y_key, "<" + std::to_string(y.size()) + " values>",
           "expected as many values as " + std::string(x_key) + " (" + std::to_string(x.size()) + ")");
  }
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (x[i] < x[i - 1] || (strictly_increasing && x[i] == x[i - 1])) {
      const std::string k = std::string(x_key) + "[" + std::to_string(i) + "]";
      r.fail(k.c_str(), fmt(x[i]),
             std::string(strictly_increasing ? "must exceed" : "must not be below") + " the previous point " +
                 fmt(x[i - 1]));
    }
  }
  c.count = x.size();
  for (std::size_t i = 0; i < x.size(); ++i) {
    c.x[i] = x[i] * x_scale;
    c.torque_Nm[i] = y[i];
  }
}

void visit_effort(ConfigReader& r, EffortScript& e) {
  curve(r, "time_s", "torque_Nm", e.time, 0.0, 1e6, "s", 1.0, false);
  if (r.has("phase")) {
    ConfigReader p = r.child("phase");
    if (!p.has("period_s")) p.fail("period_s", "<missing>", "required key, allowed (0, 10000] s");
    positive(p, "period_s", e.period_s, 1e4, "s");
    p.number("start_s", e.phase_start_s, 0.0, 1e6, "s");
    if (!p.has("phase_pct")) p.fail("phase_pct", "<missing>", "required key: the curve's phases, [0, 100)");
    curve(p, "phase_pct", "torque_Nm", e.phase, 0.0, 100.0, "%", 0.01, true);
    if (e.phase.x[e.phase.count - 1] >= 1.0) {
      const std::string k = "phase_pct[" + std::to_string(e.phase.count - 1) + "]";
      p.fail(k.c_str(), "100", "out of range, allowed [0, 100) % (100 is the next cycle's 0)");
    }
    p.finish();
  }
  r.number("assist_gain_Nm_s_rad", e.assist_gain_Nm_s_rad, -100.0, 100.0, "N m s/rad");
  r.number("assist_torque_max_Nm", e.assist_torque_max_Nm, 0.0, 200.0, "N m");
}

void visit_patient(ConfigReader& top, PatientWorld& p) {
  if (!top.has("patient")) {
    p.present = false;
    top.child("patient");  // marks it visited
    return;
  }
  ConfigReader r = top.child("patient");
  r.boolean("present", p.present);
  r.number("height_m", p.height_m, 1.0, 2.5, "m");
  r.number("mass_kg", p.mass_kg, 20.0, 250.0, "kg");
  std::string sex = p.sex == Sex::kFemale ? "female" : "male";
  r.choice("sex", sex, {"female", "male"});
  p.sex = sex == "female" ? Sex::kFemale : Sex::kMale;
  r.number("leg_mass_scale", p.leg_mass_scale, 0.0, 3.0, "");
  per_joint(r, "passive", p.passive, false, visit_passive);
  per_joint(r, "spasticity", p.spasticity, false, visit_spasticity);
  per_joint(r, "effort", p.effort, false, visit_effort);
  r.finish();
}

// ---- mechanics and sensors ----

void visit_end_stop(ConfigReader& r, EndStopParams& s) {
  r.boolean("present", s.present);
  angle_deg(r, "min_deg", s.min_rad, -kAngleMax_deg, kAngleMax_deg, true);
  angle_deg(r, "max_deg", s.max_rad, -kAngleMax_deg, kAngleMax_deg, true);
  ordered(r, "max_deg", s.min_rad, s.max_rad, "min_deg");
  positive(r, "stiffness_Nm_rad", s.stiffness_Nm_rad, 1e5, "N m/rad");
  r.number("damping_Nm_s_rad", s.damping_Nm_s_rad, 0.0, 1e3, "N m s/rad");
}

void visit_thermal(ConfigReader& r, ThermalParams& t) {
  r.number("ambient_C", t.ambient_C, -40.0, 100.0, "C");
  r.number("initial_C", t.initial_C, -40.0, 200.0, "C");
  positive(r, "thermal_resistance_K_W", t.thermal_resistance_K_W, 100.0, "K/W");
  // At least 0.1 s = 1000 steps of 0.1 ms: the explicit per-step update stays accurate.
  r.number("time_constant_s", t.time_constant_s, 0.1, 1e5, "s");
  r.number("resistance_ref_C", t.resistance_ref_C, -40.0, 200.0, "C");
}

void visit_joint_sensor(ConfigReader& r, JointSensorParams& s) {
  r.boolean("present", s.present);
  r.integer("bits", s.bits, 8, 16);
  std::int64_t zero = s.zero_offset_counts;
  r.integer("zero_offset_counts", zero, 0, (std::int64_t{1} << s.bits) - 1);
  s.zero_offset_counts = static_cast<std::int32_t>(zero);
  r.integer("direction", s.direction, -1, 1);
  if (s.direction == 0) r.fail("direction", "0", "allowed values: -1, 1");
  angle_deg(r, "offset_error_deg", s.offset_error_rad, -180.0, 180.0, false);
  double noise_deg = s.noise_rad / kDeg;
  r.number("noise_deg", noise_deg, 0.0, 10.0, "deg");
  s.noise_rad = noise_deg * kDeg;
  positive(r, "period_s", s.period_s, 1.0, "s");
}

void visit_encoders(ConfigReader& top, World& w) {
  ConfigReader r = top.child("encoders");
  std::array<double, kJointCount> counts{};
  for (std::size_t j = 0; j < kJointCount; ++j) counts[j] = w.encoder_start_counts[j];
  constexpr double kMax = 2147483647.0;
  r.numbers("start_counts", counts, -kMax - 1.0, kMax, "counts");
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (counts[j] != std::floor(counts[j])) {
      const std::string k = "start_counts[" + std::to_string(j) + "]";
      r.fail(k.c_str(), fmt(counts[j]), "expected an integer");
    }
    w.encoder_start_counts[j] = static_cast<std::int32_t>(counts[j]);
  }
  r.finish();
}

void visit_start(ConfigReader& top, StartPose& s) {
  if (top.has("start_q_deg") && top.has("start_random")) {
    top.fail("start_random", "<map>", "give either start_q_deg or start_random, not both");
  }
  if (top.has("start_q_deg")) {
    std::array<double, kJointCount> q{};
    top.numbers("start_q_deg", q, -kAngleMax_deg, kAngleMax_deg, "deg");
    for (std::size_t j = 0; j < kJointCount; ++j) s.q_rad[j] = q[j] * kDeg;
    s.given = true;
  }
  ConfigReader r = top.child("start_random");
  if (top.has("start_random")) {
    s.random = true;
    std::int64_t seed = 1;
    r.integer("seed", seed, 0, std::numeric_limits<std::int64_t>::max());
    s.seed = static_cast<std::uint64_t>(seed);
    double range_deg = 0.0;
    r.required_number("range_deg", range_deg, 0.0, 180.0, "deg");
    s.range_rad = range_deg * kDeg;
    if (r.has("center_deg")) {
      std::array<double, kJointCount> c{};
      r.numbers("center_deg", c, -kAngleMax_deg, kAngleMax_deg, "deg");
      for (std::size_t j = 0; j < kJointCount; ++j) s.q_rad[j] = c[j] * kDeg;
      s.given = true;
    }
  }
  r.finish();
}

}  // namespace

World load_world(const std::string& path) {
  ConfigReader r = ConfigReader::load_file(path);
  World w;
  w.path = path;
  r.text("description", w.description);
  visit_robot(r, std::filesystem::path(path).parent_path(), w);
  visit_patient(r, w.patient);
  // Without an end_stops section the joints have none; a named joint needs min_deg and max_deg.
  for (EndStopParams& s : w.end_stops) s.present = false;
  std::array<EndStopParams, kJointCount> stops{};
  const auto named = per_joint(r, "end_stops", stops, false, visit_end_stop);
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (named[j]) w.end_stops[j] = stops[j];
  }
  per_joint(r, "thermal", w.thermal, true, visit_thermal);
  per_joint(r, "joint_sensors", w.joint_sensors, true, visit_joint_sensor);
  visit_encoders(r, w);
  visit_start(r, w.start);
  std::int64_t seed = static_cast<std::int64_t>(w.noise_seed);
  r.integer("noise_seed", seed, 0, std::numeric_limits<std::int64_t>::max());
  w.noise_seed = static_cast<std::uint64_t>(seed);
  r.finish();
  return w;
}

}  // namespace llrr::sim
