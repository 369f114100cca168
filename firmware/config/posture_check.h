#pragma once
// The posture consistency check of the board loader: the board's `posture:` and its limits
// must describe the same installation. Refused (naming file, key, value and the reason):
//   * the posture's neutral (firmware/exercise/posture.h; seated: hip and knee flexed 90 deg)
//     outside the soft limits: the robot could not hold the leg where it is strapped in;
//   * with a patient attached (not a commissioning board): soft limits that, mapped back to
//     anatomical angles, go beyond the widest normal range of motion of the tabulated sources
//     (human_rom_deg below), and hard limits that do not contain the posture's passive rest,
//     where a relaxed leg goes once the drives let go (standing: hanging, with the foot in its
//     passive plantarflexion; seated: the foot's): a fault that cuts a joint must not end with
//     the limb past a hard limit or on the robot's end stop;
//   * a session_end.rest_pose_deg outside the soft limits.
#include <array>

#include "sim/yaml/config_reader.h"

namespace llrr::firmware {

struct BoardConfig;

// The widest normal value of each motion (degrees) among the sources of the project's range of
// motion table: Merck, VA-style, AAOS 1965, CDC (Soucie 2011) 20-44 and 45-69, women and men.
struct HumanRom {
  static constexpr double kHipFlexion_deg = 133.8;       // CDC women 20-44
  static constexpr double kHipExtension_deg = 30.0;      // VA-style
  static constexpr double kKneeFlexion_deg = 141.9;      // CDC women 20-44
  static constexpr double kKneePastStraight_deg = 10.0;  // AAOS 1965
  static constexpr double kAnkleDorsiflexion_deg = 20.0;     // Merck, VA-style
  static constexpr double kAnklePlantarflexion_deg = 62.1;   // CDC women 20-44
  // Where a relaxed foot hangs once its drive lets go: gravity (the foot's ~1.5 N m against the
  // drive's 0.9 N m static friction) takes it to the end of its passive range; the mean passive
  // plantarflexion of adult men (CDC men 20-44, passive, n = 674) is 54.6 deg.
  static constexpr double kAnklePassiveHang_deg = 54.6;
};

// Throws sim::yaml::ConfigError. `limits` is the board's limits: section, `session_end` its
// session_end: section (may be absent), for the error's file, line and key.
void check_posture_consistency(sim::yaml::ConfigReader limits, sim::yaml::ConfigReader session_end,
                               const BoardConfig& board);

}  // namespace llrr::firmware
