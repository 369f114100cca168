#pragma once
// A rehabilitation exercise as read from its YAML file (format: README.md). Angles here are
// anatomical and already in SI (rad, rad/s); the file is in degrees. Not real-time.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "sim/yaml/config_reader.h"

namespace llrr::firmware {

using ConfigError = llrr::sim::yaml::ConfigError;

enum class ExerciseType { kCpm, kGait };

// Continuous passive motion of one joint: `repetitions` times (from -> to, hold, to -> from, hold).
struct CpmExercise {
  std::size_t joint = 1;  // 0 hip, 1 knee, 2 ankle
  double from_rad = 0.0;
  double to_rad = 0.0;
  double speed_rad_s = 0.0;  // MEAN speed of each sweep: a sweep lasts |to - from| / speed
  int repetitions = 1;
  double hold_s = 0.0;  // at each end
  // The other joints' anatomical angles; empty = keep the pose they have when the exercise starts.
  std::array<std::optional<double>, 3> hold_pose_rad{};
};

struct GaitCurve {
  std::vector<double> phase;      // of the cycle, [0, 1), strictly increasing
  std::vector<double> angle_rad;  // anatomical
};

struct GaitExercise {
  double period_s = 2.0;
  int cycles = 1;  // full-amplitude cycles, between one fade-in and one fade-out period
  double amplitude_scale = 1.0;  // multiplies every keyframe angle (about anatomical neutral)
  std::array<GaitCurve, 3> curves{};
};

struct Exercise {
  std::string name;
  std::string source;  // the file, or "built-in" and the file it was embedded from
  std::string description;
  ExerciseType type = ExerciseType::kCpm;
  CpmExercise cpm{};
  GaitExercise gait{};
};

// A built-in name (see builtin_exercises.h) or the path of a YAML file. Throws ConfigError
// naming the file, the key, the value and what is allowed.
Exercise load_exercise(const std::string& name_or_path);
// The same from text; `file_label` stands for the file in messages.
Exercise load_exercise_string(const std::string& yaml_text, const std::string& file_label);
Exercise read_exercise(llrr::sim::yaml::ConfigReader& reader, const std::string& default_name);

}  // namespace llrr::firmware
