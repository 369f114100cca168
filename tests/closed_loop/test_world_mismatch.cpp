// Model mismatch: in every shipped world (boards/sim/worlds/*.yaml) the controller keeps the
// nominal model (the board's robot plus the reference patient's leg from the profile), while
// the plant simulates that world. Computed torque meets the tracking targets there:
// cpm-knee rms < 0.5 deg and max < 1.5 deg on every joint, gait (0.5 Hz, 10 strides) rms < 1.5
// deg, no fault, no refusal. The gait runs at 70 % of its amplitude: at full amplitude it is
// beyond the hip drive with the patient's leg, which the feasibility check refuses before
// anything moves (FullGaitIsRefusedBeforeAnythingMoves; world_support.h). The errors are reference minus the plant's TRUE angle
// (world_support.h's TruthProbe), not the firmware's estimate, which cannot see a joint
// sensor's mounting offset. PID and impedance are run for the record
// (firmware/control/README.md's table): asserted to run (planned, enabled, not refused), their
// figures and their ends only printed: in most worlds they end in a fault (the table says
// which), a measured outcome, not a target.
#include <gtest/gtest.h>

#include <string>

#include "tests/closed_loop/world_support.h"

namespace llrr::firmware::world_test {
namespace {

class WorldMismatch : public ::testing::TestWithParam<std::string> {};

void record(const WorldRun& w, const std::string& prefix) {
  for (std::size_t j = 0; j < 3; ++j) {
    const std::string n = prefix + "_" + std::string(hal::kJointNames[j]);
    ::testing::Test::RecordProperty(n + "_true_rms_error_deg", std::to_string(w.truth.rms_deg[j]));
    ::testing::Test::RecordProperty(n + "_true_max_error_deg", std::to_string(w.truth.max_deg[j]));
  }
}

TEST_P(WorldMismatch, ComputedTorqueCpmKneeTracksWithinTargets) {
  const WorldRun w = run_in_world(world_file(GetParam()), "cpm-knee", "computed-torque");
  print_run(GetParam(), w);
  record(w, "cpm_knee");
  ASSERT_EQ(w.result.end, SessionEnd::kCompleted) << w.result.reason;
  EXPECT_TRUE(w.result.faults.empty());
  // The exercise ran: 4 s of sweeps plus holds, and the knee reached its 60 deg of flexion.
  EXPECT_GT(static_cast<double>(w.truth.samples), 4.0 * w.result.rate_hz);
  EXPECT_NEAR(w.result.max_abs_angle_deg[1], 60.0, 1.5);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_LT(w.truth.rms_deg[j], 0.5) << hal::kJointNames[j];
    EXPECT_LT(w.truth.max_deg[j], 1.5) << hal::kJointNames[j];
  }
}

TEST_P(WorldMismatch, ComputedTorqueGaitTracksWithinTargets) {
  const WorldRun w = run_in_world(world_file(GetParam()), gait_at_amplitude(kGaitAmplitudeInWorld), "computed-torque");
  print_run(GetParam(), w);
  record(w, "gait");
  for (std::size_t j = 0; j < 3; ++j) EXPECT_LT(w.truth.rms_deg[j], 1.5) << hal::kJointNames[j];
  if (GetParam() == "heavy-leg") {
    // The leg is 30 % heavier than the profile says: the hip draws more current than planned
    // (8.8 A rms) and its winding cannot carry that for the whole 24 s. The estimate stops the
    // session before the winding's limit (fault 33, a controlled stop); the plan, made with
    // the profile's leg, fitted. Tracking met the target until then.
    ASSERT_EQ(w.result.end, SessionEnd::kFault) << w.result.reason;
    ASSERT_FALSE(w.result.faults.empty());
    EXPECT_EQ(w.result.faults.front().code, FaultCode::kWindingTemperature) << w.result.reason;
    EXPECT_EQ(w.result.faults.front().joint, 0);
    EXPECT_GT(static_cast<double>(w.truth.samples), 15.0 * w.result.rate_hz);
    return;
  }
  ASSERT_EQ(w.result.end, SessionEnd::kCompleted) << w.result.reason;
  EXPECT_TRUE(w.result.faults.empty());
  EXPECT_GT(static_cast<double>(w.truth.samples), 20.0 * w.result.rate_hz);
}

// For the record: the controllers without the full model (PID) or with a compliant law
// (impedance, 100 % guidance) in the same worlds.
TEST_P(WorldMismatch, PidAndImpedanceFiguresForTheRecord) {
  for (const char* c : {"pid", "impedance"}) {
    for (const std::string& e : {std::string("cpm-knee"), gait_at_amplitude(kGaitAmplitudeInWorld)}) {
      const WorldRun w = run_in_world(world_file(GetParam()), e, c);
      print_run(GetParam(), w);
      EXPECT_NE(w.result.end, SessionEnd::kRefused) << c << " " << e << ": " << w.result.reason;
      EXPECT_NE(w.result.end, SessionEnd::kError) << c << " " << e << ": " << w.result.reason;
      EXPECT_GT(w.truth.samples, 0u) << c << " " << e << ": the exercise never ran";
    }
  }
}

// The open point behind the 70 %: the full-amplitude gait needs more than the hip drive's
// voltage with the reference patient's leg (the controller's model, the same in every world),
// so it is refused, naming the drive, and nothing is enabled.
TEST(WorldMismatchGait, FullGaitIsRefusedBeforeAnythingMoves) {
  const WorldRun w = run_in_world(world_file("nominal"), "gait", "computed-torque");
  EXPECT_EQ(w.result.end, SessionEnd::kRefused);
  EXPECT_EQ(w.result.cycles, 0u);
  EXPECT_NE(w.result.reason.find("beyond the hip drive"), std::string::npos) << w.result.reason;
  EXPECT_TRUE(w.result.telemetry.empty());
}

INSTANTIATE_TEST_SUITE_P(ShippedWorlds, WorldMismatch, ::testing::ValuesIn(kShippedWorlds),
                         [](const ::testing::TestParamInfo<std::string>& i) {
                           std::string n = i.param;
                           for (char& ch : n) {
                             if (ch == '-') ch = '_';
                           }
                           return n;
                         });

}  // namespace
}  // namespace llrr::firmware::world_test
