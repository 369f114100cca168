#pragma once
// Exercises compiled into the binary, so `--exercise cpm-knee` needs no file. Each text is a
// byte-for-byte copy of firmware/exercise/builtin/<name>.yaml (a test keeps them in sync).
#include <span>
#include <string_view>

namespace llrr::firmware {

struct BuiltinExercise {
  const char* name;
  const char* file;  // relative to the repository root
  const char* yaml;
};

std::span<const BuiltinExercise> builtin_exercises() noexcept;
const BuiltinExercise* find_builtin_exercise(std::string_view name) noexcept;

}  // namespace llrr::firmware
