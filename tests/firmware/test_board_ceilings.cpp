// The board loader's ceilings on the safety parameters (firmware/README.md, "Ceilings on the
// safety parameters"): the shipped sim board, edited one key at a time to just past its
// ceiling, is refused naming file, key, value and ceiling; edited to the ceiling itself it
// loads. The ceilings are written out here from the README's table, not read from the code.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "firmware/config/board_config.h"
#include "sim/yaml/config_reader.h"
#include "tests/support/board_load_error.h"
#include "tests/support/board_text.h"

namespace llrr::firmware {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

const std::string kSrc = LLRR_SOURCE_DIR;

using test::edited;

// Loads `text` from a file; returns the error ("" when it loads).
std::string load_error(const std::string& text, const std::string& name) {
  return test::board_load_error(text, "llrr_ceiling_" + name);
}
using test::sim_board_text;

struct Case {
  const char* name;
  const char* from;      // text of the shipped board
  const char* over;      // just past the ceiling
  const char* at;        // at the ceiling (loads); nullptr: no such value to try
  const char* key;       // the key path the error names, with the value
  const char* ceiling;   // the ceiling as the error states it
};

// Joints: hip current_max_A 19, knee 15, ankle 10 make each joint's line unique.
const Case kCases[] = {
    {"velocity", "velocity_max_deg_s: 250, current_max_A: 19", "velocity_max_deg_s: 251, current_max_A: 19",
     "velocity_max_deg_s: 250, current_max_A: 19", "limits.hip.velocity_max_deg_s = 251", "ceiling of 250 deg/s"},
    {"current_stall", "current_max_A: 19,", "current_max_A: 20,", "current_max_A: 19.99,",
     "limits.hip.current_max_A = 20", "stall current of 20 A (supply_V 24 V / resistance_Ohm 1.2 Ohm)"},
    {"tracking", "current_max_A: 15, tracking_error_max_deg: 5", "current_max_A: 15, tracking_error_max_deg: 10.5",
     "current_max_A: 15, tracking_error_max_deg: 10", "limits.knee.tracking_error_max_deg = 10.5", "ceiling of 10 deg"},
    {"corridor", "current_max_A: 15, tracking_error_max_deg: 5, tracking_corridor_deg: 30",
     "current_max_A: 15, tracking_error_max_deg: 5, tracking_corridor_deg: 41",
     "current_max_A: 15, tracking_error_max_deg: 5, tracking_corridor_deg: 40", "limits.knee.tracking_corridor_deg = 41",
     "ceiling of 40 deg"},
    {"encoder_jump", "current_max_A: 10, tracking_error_max_deg: 5",
     "current_max_A: 10, tracking_error_max_deg: 5, encoder_jump_max_deg: 11",
     "current_max_A: 10, tracking_error_max_deg: 5, encoder_jump_max_deg: 10", "limits.ankle.encoder_jump_max_deg = 11",
     "ceiling of 10 deg"},
    {"torque_cap", "torque_max_Nm: 21.6", "torque_max_Nm: 23", "torque_max_Nm: 22.8", "limits.knee.torque_max_Nm = 23",
     "ceiling of 22.8 N m, the torque at current_max_A (15 A x Kg Km 1.52 N m/A)"},
    {"soft_hard_gap_min", "hard_min_deg: -105", "hard_min_deg: -115.5", "hard_min_deg: -115",
     "limits.hip.hard_min_deg = -115.5", "its gap to soft_min_deg is 15.5 deg, above its ceiling of 15 deg"},
    {"soft_hard_gap_max", "hard_max_deg: 125", "hard_max_deg: 126", "hard_max_deg: 125",
     "limits.ankle.hard_max_deg = 126", "its gap to soft_max_deg is 16 deg, above its ceiling of 15 deg"},
    // Inside the normal range of motion (the posture check): hip extension 30..flexion 130.
    {"hard_span", "hip:   {soft_min_deg: -100, soft_max_deg: 0,   hard_min_deg: -105, hard_max_deg: 5,",
     "hip:   {soft_min_deg: -120, soft_max_deg: 40,  hard_min_deg: -135, hard_max_deg: 46,",
     "hip:   {soft_min_deg: -120, soft_max_deg: 40,  hard_min_deg: -135, hard_max_deg: 45,",
     "limits.hip.hard_max_deg = 46", "hard span hard_max_deg - hard_min_deg is 181 deg, above its ceiling of 180 deg"},
    {"frozen_cycles", "frozen_encoder_cycles: 20", "frozen_encoder_cycles: 101", "frozen_encoder_cycles: 100",
     "limits.frozen_encoder_cycles = 101", "ceiling of 100 cycles"},
    {"frozen_speed", "frozen_min_ref_speed_deg_s: 5", "frozen_min_ref_speed_deg_s: 21", "frozen_min_ref_speed_deg_s: 20",
     "limits.frozen_min_ref_speed_deg_s = 21", "ceiling of 20 deg/s"},
    {"stale", "stale_timeout_ms: 3", "stale_timeout_ms: 20.5", "stale_timeout_ms: 20", "limits.stale_timeout_ms = 20.5",
     "ceiling of 20 ms"},
    {"enable", "enable_timeout_ms: 200", "enable_timeout_ms: 1001", "enable_timeout_ms: 1000",
     "limits.enable_timeout_ms = 1001", "ceiling of 1000 ms"},
    {"stop_time", "stop_time_s: 0.35 ", "stop_time_s: 1.5", "stop_time_s: 1", "limits.stop_time_s = 1.5",
     "ceiling of 1 s"},
    {"overruns", "max_consecutive_overruns: 5", "max_consecutive_overruns: 101", "max_consecutive_overruns: 100",
     "loop.max_consecutive_overruns = 101", "ceiling of 100 overruns"},
    {"sensor_tolerance", "tolerance_deg: 1.0", "tolerance_deg: 5.5", "tolerance_deg: 5",
     "joint_sensors.tolerance_deg = 5.5", "ceiling of 5 deg"},
    {"sensor_lost", "lost_timeout_ms: 20", "lost_timeout_ms: 101", "lost_timeout_ms: 100",
     "joint_sensors.lost_timeout_ms = 101", "ceiling of 100 ms"},
    {"winding", "winding_limit_C: 155", "winding_limit_C: 181", "winding_limit_C: 180",
     "motor_thermal.winding_limit_C = 181", "ceiling of 180 degC"},
};

TEST(BoardCeilings, ShippedSimBoardsLoad) {
  for (const char* b : {"/boards/sim/board.yaml", "/boards/sim/supine.yaml", "/boards/sim/seated.yaml",
                        "/boards/vcan-bench/board.yaml",
                        "/boards/llrr-controller/board.yaml", "/tests/closed_loop/homing/board.yaml"}) {
    EXPECT_NO_THROW((void)load_board_config(kSrc + b)) << b;
  }
}

TEST(BoardCeilings, EachKeyPastItsCeilingIsRefusedNamingFileKeyValueAndCeiling) {
  const std::string base = sim_board_text();
  ASSERT_EQ(load_error(base, "base"), "");
  for (const Case& c : kCases) {
    const std::string err = load_error(edited(base, c.from, c.over), c.name);
    const std::string file = std::string("llrr_ceiling_") + c.name + ".yaml:";
    EXPECT_THAT(err, AllOf(HasSubstr(file), HasSubstr(c.key), HasSubstr(c.ceiling))) << c.name;
    if (c.at != nullptr) {
      EXPECT_EQ(load_error(edited(base, c.from, c.at), std::string(c.name) + "_at"), "") << c.name;
    }
  }
}

// The corridor is where the tracking limit widens to at 0 % guidance: one narrower than the
// tracking error at full guidance is refused; equal, it loads (no widening); absent, it is 0
// (no widening either).
TEST(BoardCeilings, TrackingCorridorBelowTheTrackingErrorIsRefused) {
  const std::string base = sim_board_text();
  const std::string err = load_error(edited(base, "current_max_A: 10, tracking_error_max_deg: 5, tracking_corridor_deg: 30",
                                            "current_max_A: 10, tracking_error_max_deg: 5, tracking_corridor_deg: 4.5"),
                                     "corridor_below");
  EXPECT_THAT(err, AllOf(HasSubstr("llrr_ceiling_corridor_below.yaml:"), HasSubstr("limits.ankle.tracking_corridor_deg = 4.5"),
                         HasSubstr("below tracking_error_max_deg (5 deg)")));
  EXPECT_EQ(load_error(edited(base, "current_max_A: 10, tracking_error_max_deg: 5, tracking_corridor_deg: 30",
                              "current_max_A: 10, tracking_error_max_deg: 5, tracking_corridor_deg: 5"),
                       "corridor_equal"),
            "");
  const auto p = std::filesystem::path(::testing::TempDir()) / "llrr_ceiling_corridor_absent.yaml";
  std::ofstream(p) << edited(base, "current_max_A: 10, tracking_error_max_deg: 5, tracking_corridor_deg: 30,",
                             "current_max_A: 10, tracking_error_max_deg: 5,");
  const BoardConfig b = load_board_config(p.string());
  EXPECT_EQ(b.limits.joints[2].tracking_corridor_rad, 0.0);
  EXPECT_NEAR(b.limits.joints[1].tracking_corridor_rad, 30.0 * 3.14159265358979323846 / 180.0, 1e-12);
}

// The stall current follows the supply: at 12 V the hip's is 10 A, and its 19 A limit is refused.
TEST(BoardCeilings, StallCurrentFollowsTheSupply) {
  const std::string err = load_error(edited(sim_board_text(), "supply_V: 24", "supply_V: 12"), "supply12");
  EXPECT_THAT(err, AllOf(HasSubstr("limits.hip.current_max_A = 19"), HasSubstr("stall current of 10 A")));
}

// stop_time_s against the longest controlled stop: the stop peaks at 1.5 v / T, so from the
// fastest joint's velocity limit v at the nominal 20 rad/s^2 it lasts max(0.25 s, 1.5 v / 20).
// At the shipped 250 deg/s that is 1.5 x 4.3633 / 20 = 0.3272 s: 0.3 s is refused, 0.33 s loads.
TEST(BoardStopTime, ShorterThanTheLongestControlledStopIsRefusedNamingWhatItMustBe) {
  const std::string base = sim_board_text();
  const std::string err = load_error(edited(base, "stop_time_s: 0.35 ", "stop_time_s: 0.3 "), "stop_short");
  EXPECT_THAT(err, AllOf(HasSubstr("llrr_ceiling_stop_short.yaml:"), HasSubstr("limits.stop_time_s = 0.3"),
                         HasSubstr("longest controlled stop these limits can produce, 0.3272 s"),
                         HasSubstr("velocity_max_deg_s 250"), HasSubstr("must be at least 0.3272 s")));
  EXPECT_EQ(load_error(edited(base, "stop_time_s: 0.35 ", "stop_time_s: 0.33 "), "stop_enough"), "");
}

// The longest stop follows the fastest joint: the knee alone at 100 deg/s leaves the hip and
// ankle at 250 (still 0.3272 s); every joint at 100 deg/s gives 1.5 x 1.7453 / 20 = 0.1309 s,
// under the 0.25 s minimum, so 0.25 s loads and 0.24 s is refused.
TEST(BoardStopTime, FollowsTheFastestJointAndTheMinimumDuration) {
  std::string slow = sim_board_text();
  for (int j = 0; j < 3; ++j) slow = edited(slow, "velocity_max_deg_s: 250,", "velocity_max_deg_s: 100,");
  EXPECT_EQ(load_error(edited(slow, "stop_time_s: 0.35 ", "stop_time_s: 0.25 "), "stop_slow_ok"), "");
  EXPECT_THAT(load_error(edited(slow, "stop_time_s: 0.35 ", "stop_time_s: 0.24 "), "stop_slow_short"),
              AllOf(HasSubstr("limits.stop_time_s = 0.24"), HasSubstr("must be at least 0.25 s")));
  const std::string knee_slow = edited(sim_board_text(), "velocity_max_deg_s: 250, current_max_A: 15",
                                       "velocity_max_deg_s: 100, current_max_A: 15");
  EXPECT_THAT(load_error(edited(knee_slow, "stop_time_s: 0.35 ", "stop_time_s: 0.3 "), "stop_knee_slow"),
              AllOf(HasSubstr("from the hip's velocity_max_deg_s 250"), HasSubstr("must be at least 0.3272 s")));
}

}  // namespace
}  // namespace llrr::firmware
