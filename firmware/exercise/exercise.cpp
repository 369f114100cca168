#include "firmware/exercise/exercise.h"

#include <filesystem>
#include <numbers>
#include <sstream>

#include "firmware/exercise/builtin_exercises.h"
#include "firmware/exercise/joint_names.h"
#include "firmware/trajectory/periodic_spline.h"

namespace llrr::firmware {
namespace {

using llrr::sim::yaml::ConfigReader;
constexpr double kDeg = std::numbers::pi / 180.0;

std::string builtin_list() {
  std::string s;
  for (const BuiltinExercise& b : builtin_exercises()) s += (s.empty() ? "" : ", ") + std::string(b.name);
  return s;
}

std::string scalar_of(const ConfigReader& r, const std::string& key) {
  const YAML::Node n = r.node()[key];
  return n.IsScalar() ? n.Scalar() : "<" + key + ">";
}

// A map keyed by joint name: every key must be a joint (the message lists the allowed ones).
void check_joint_keys(const ConfigReader& r) {
  for (const std::string& k : r.keys()) {
    if (!joint_index(k)) {
      r.fail(k.c_str(), scalar_of(r, k), std::string("unknown joint '") + k + "', allowed: " + kJointNameList);
    }
  }
}

void read_cpm(ConfigReader& r, CpmExercise& cpm) {
  std::string joint = "knee";
  if (!r.has("joint")) r.fail("joint", "<missing>", std::string("required key, allowed: ") + kJointNameList);
  r.choice("joint", joint, {"hip", "knee", "ankle"});
  cpm.joint = *joint_index(joint);
  double from_deg = 0.0;
  double to_deg = 0.0;
  double speed_deg_s = 0.0;
  r.required_number("from_deg", from_deg, -180.0, 180.0, "deg");
  r.required_number("to_deg", to_deg, -180.0, 180.0, "deg");
  r.required_number("speed_deg_s", speed_deg_s, 0.1, 360.0, "deg/s");
  if (from_deg == to_deg) r.fail("to_deg", scalar_of(r, "to_deg"), "equals from_deg: the exercise would not move");
  r.integer("repetitions", cpm.repetitions, 1, 1000);
  r.number("hold_s", cpm.hold_s, 0.0, 600.0, "s");
  cpm.from_rad = from_deg * kDeg;
  cpm.to_rad = to_deg * kDeg;
  cpm.speed_rad_s = speed_deg_s * kDeg;

  ConfigReader pose = r.child("hold_pose_deg");
  check_joint_keys(pose);
  for (std::size_t j = 0; j < 3; ++j) {
    if (!pose.has(kJointNames[j])) continue;
    if (j == cpm.joint) {
      pose.fail(kJointNames[j], scalar_of(pose, kJointNames[j]),
                std::string("the ") + kJointNames[j] + " is the CPM joint: its motion is from_deg/to_deg");
    }
    double deg = 0.0;
    pose.number(kJointNames[j], deg, -180.0, 180.0, "deg");
    cpm.hold_pose_rad[j] = deg * kDeg;
  }
  pose.finish();
}

void read_curve(ConfigReader& c, GaitCurve& curve) {
  if (!c.has("phase_pct")) c.fail("phase_pct", "<missing>", "required key: keyframe phases in % of the cycle");
  if (!c.has("angle_deg")) c.fail("angle_deg", "<missing>", "required key: keyframe angles in degrees");
  std::vector<double> phase_pct;
  std::vector<double> angle_deg;
  c.number_list("phase_pct", phase_pct, PeriodicSpline::kMinKnots, PeriodicSpline::kMaxKnots, 0.0, 99.999, "%");
  c.number_list("angle_deg", angle_deg, PeriodicSpline::kMinKnots, PeriodicSpline::kMaxKnots, -180.0, 180.0, "deg");
  if (angle_deg.size() != phase_pct.size()) {
    c.fail("angle_deg", "<" + std::to_string(angle_deg.size()) + " values>",
           "needs one angle per phase_pct entry (" + std::to_string(phase_pct.size()) + ")");
  }
  for (std::size_t i = 1; i < phase_pct.size(); ++i) {
    if (!(phase_pct[i] > phase_pct[i - 1])) {
      const std::string k = "phase_pct[" + std::to_string(i) + "]";
      std::ostringstream v;
      v << phase_pct[i];
      c.fail(k.c_str(), v.str(), "phases must increase strictly (previous " + std::to_string(phase_pct[i - 1]) + ")");
    }
  }
  c.finish();
  curve.phase.clear();
  curve.angle_rad.clear();
  for (std::size_t i = 0; i < phase_pct.size(); ++i) {
    curve.phase.push_back(phase_pct[i] / 100.0);
    curve.angle_rad.push_back(angle_deg[i] * kDeg);
  }
}

void read_gait(ConfigReader& r, GaitExercise& gait) {
  r.required_number("period_s", gait.period_s, 0.5, 60.0, "s");
  r.integer("cycles", gait.cycles, 1, 1000);
  r.number("amplitude_scale", gait.amplitude_scale, 0.01, 2.0);
  ConfigReader curves = r.required_child("curves");
  check_joint_keys(curves);
  for (std::size_t j = 0; j < 3; ++j) {
    if (!curves.has(kJointNames[j])) {
      curves.fail(kJointNames[j], "<missing>", "required: a curve for each of " + std::string(kJointNameList));
    }
    ConfigReader c = curves.child(kJointNames[j]);
    read_curve(c, gait.curves[j]);
  }
  curves.finish();
}

}  // namespace

Exercise read_exercise(ConfigReader& r, const std::string& default_name) {
  Exercise e;
  e.name = default_name;
  e.source = r.file();
  r.text("name", e.name);
  r.text("description", e.description);
  std::string type = "cpm";
  if (!r.has("type")) r.fail("type", "<missing>", "required key, allowed values: cpm, gait");
  r.choice("type", type, {"cpm", "gait"});
  if (type == "cpm") {
    e.type = ExerciseType::kCpm;
    read_cpm(r, e.cpm);
  } else {
    e.type = ExerciseType::kGait;
    read_gait(r, e.gait);
  }
  r.finish();
  return e;
}

Exercise load_exercise_string(const std::string& yaml_text, const std::string& file_label) {
  ConfigReader r = ConfigReader::load_string(yaml_text, file_label);
  return read_exercise(r, std::filesystem::path(file_label).stem().string());
}

Exercise load_exercise(const std::string& name_or_path) {
  if (const BuiltinExercise* b = find_builtin_exercise(name_or_path)) {
    ConfigReader r = ConfigReader::load_string(b->yaml, std::string("built-in ") + b->file);
    return read_exercise(r, b->name);
  }
  // Something at that path (a directory, a FIFO, an unreadable file) is refused by the
  // reader with its own reason; only a name that is nothing at all gets the list.
  std::error_code ec;
  if (!std::filesystem::exists(name_or_path, ec)) {
    throw ConfigError("exercise '" + name_or_path + "': neither a built-in exercise (" + builtin_list() +
                      ") nor a file");
  }
  ConfigReader r = ConfigReader::load_file(name_or_path);
  return read_exercise(r, std::filesystem::path(name_or_path).stem().string());
}

}  // namespace llrr::firmware
