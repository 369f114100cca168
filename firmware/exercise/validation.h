#pragma once
// Before an exercise starts, every point of it is checked: the soft start from the measured
// pose, the exercise, and a soft stop requested at any moment along it. Not real-time.
#include <optional>
#include <string>

#include "firmware/exercise/exercise_limits.h"

namespace llrr::firmware {

class ExercisePlayer;

// Samples position, velocity and acceleration of every joint every limits.sample_period_s, and
// the soft stop from every limits.stop_check_period_s. Returns the first violation as a
// message naming the exercise, its file, the joint, the value (anatomical and model), the
// time, the phase and the limit; std::nullopt when everything fits.
std::optional<std::string> validate(const ExercisePlayer& player, const ExerciseLimits& limits);

}  // namespace llrr::firmware
