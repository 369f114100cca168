#pragma once
// Joint names as they appear in exercise and board files, in the fixed order hip, knee, ankle.
#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace llrr::firmware {

inline constexpr std::array<const char*, 3> kJointNames{"hip", "knee", "ankle"};
// The anatomical motion a positive angle of that joint means.
inline constexpr std::array<const char*, 3> kAnatomicalMotionNames{"flexion", "flexion", "dorsiflexion"};
inline constexpr const char* kJointNameList = "hip, knee, ankle";

inline std::optional<std::size_t> joint_index(std::string_view name) noexcept {
  for (std::size_t j = 0; j < kJointNames.size(); ++j) {
    if (name == kJointNames[j]) return j;
  }
  return std::nullopt;
}

}  // namespace llrr::firmware
