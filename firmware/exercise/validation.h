#pragma once
// Before an exercise starts, every point of it is checked: the soft start from the measured
// pose, the exercise, and a soft stop requested at any moment along it. Not real-time.
//
// The cost does not grow with the repetitions: of a plan that repeats, only the first and the
// last copy are walked (plan_windows.h says why that covers every point of it).
#include <cstdint>
#include <limits>
#include <optional>
#include <string>

#include "firmware/exercise/exercise_limits.h"
#include "firmware/exercise/plan_windows.h"

namespace llrr::firmware {

class ExercisePlayer;

// What a validation evaluated (for tests and benchmarks: the cost, without timing it).
struct ValidationWork {
  std::uint64_t plan_samples = 0;  // points of the plan
  std::uint64_t stops = 0;         // soft stops planned
  std::uint64_t stop_samples = 0;  // points of those stops
  std::uint64_t refined_samples = 0;  // extra points spent finding the first copy's peaks
};

struct ValidationOptions {
  // The session ends (soft stop) by this player time: the plan after it is never played.
  double until_s = std::numeric_limits<double>::infinity();
  bool exhaustive = false;  // walk every repetition (what the bounded walk is tested against)
  ValidationWork* work = nullptr;
};

// Samples position, velocity and acceleration of every joint every limits.sample_period_s, and
// the soft stop from every limits.stop_check_period_s (and from the end). Returns the first
// violation as a message naming the exercise, its file, the joint, the value (anatomical and
// model), the time, the phase and the limit; std::nullopt when everything fits.
std::optional<std::string> validate(const ExercisePlayer& player, const ExerciseLimits& limits,
                                    const ValidationOptions& options = {});

// The stretches validate() and the drive feasibility check walk (margin: two stop periods).
PlanScope validation_scope(const ExercisePlayer& player, const ExerciseLimits& limits, double until_s,
                           bool exhaustive);

}  // namespace llrr::firmware
