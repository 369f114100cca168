// The bench in the hard world, as the simulation runs it (boards/vcan-bench/board.yaml names
// the nominal world, like boards/sim/board.yaml): the firmware references the incremental
// motor encoders to the JOINT_SENSOR frames over CAN, whatever the drives' counters read at
// power-up and wherever the leg starts, starts without a jump and tracks to the simulation's
// targets against the emulator's TRUE angles; with the reference patient's leg the
// full-amplitude gait is refused before anything moves (beyond the hip drive's voltage) and
// the gait at 70 % of its amplitude completes (tests/closed_loop/world_support.h).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "firmware/app/session.h"
#include "tests/closed_loop/world_support.h"
#include "tests/vcan/bench/bench_describe.h"
#include "tests/vcan/bench/bench_support.h"
#include "tests/vcan/bench/bench_truth.h"
#include "hal/angle_counts.h"

namespace llrr {
namespace {

using firmware::SessionEnd;

firmware::SessionOptions bench_session(const std::string& exercise) {
  firmware::SessionOptions o;
  o.board_path = bench::kBenchBoard;
  o.exercise = exercise;
  o.controller = "computed-torque";
  o.plots = false;
  o.keep_telemetry = true;
  return o;
}

using bench::describe;

const hal::DriveProtocol& protocol() {
  static const hal::DriveProtocol p(hal::load_can_config(LLRR_SOURCE_DIR "/boards/vcan-bench/can.yaml"));
  return p;
}

// The emulator in the nominal world, or in a world derived from it.
tools::EmulatorConfig emulator_in(const std::string& world) {
  tools::PlantOverrides o;
  o.world = world;
  tools::EmulatorConfig c = tools::emulator_config_from_board(bench::kBenchBoard, o);
  c.command_timeout_ns = 2'000'000'000;  // as bench_emulator_config(): out of virtual time's way
  return c;
}

// The leg away from the standing neutral (hip flexed 7, knee flexed 35, ankle dorsiflexed
// 7 deg: inside what the drives hold with the patient's leg, tests/closed_loop/
// test_world_random_starts.cpp) and the drives' counters anywhere: the hip's beyond the
// wire's 24 bits, the knee's 608 counts below the 24-bit wrap (its sweep crosses it), the
// ankle's small.
TEST(BenchWorld, OffNeutralStartAndCountersAnywhereReferenceOverCanAndTrackTheTruth) {
  const std::array<double, 3> q0_deg{-83.0, -35.0, 97.0};
  const std::string world = firmware::world_test::derived_world(
      "nominal", "bench_off_neutral",
      {{"encoders:", "encoders: {start_counts: [-1234567890, 8388000, 123457]}"},
       {"start_q_deg:", "start_q_deg: [-83, -35, 97]"}});
  const tools::EmulatorConfig cfg = emulator_in(world);
  bench::EmulatorThread emu(cfg);
  const firmware::SessionResult r = firmware::run_session(bench_session("cpm-knee"));
  emu.stop();
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << describe(r);
  EXPECT_TRUE(r.faults.empty()) << describe(r);
  ASSERT_TRUE(r.referencing.has_value());
  EXPECT_EQ(r.referencing->method, "joint-sensor");
  EXPECT_TRUE(r.referencing->ok);
  EXPECT_LE(r.referencing->t_s, 0.1) << "within joint_sensors.reference_timeout_ms";
  for (std::size_t j = 0; j < 3; ++j) EXPECT_LT(r.start_step_deg[j], 0.1) << hal::kJointNames[j];

  const auto& cmds = emu.drives().commands();
  ASSERT_FALSE(cmds.empty());
  // The limb really started there: 1 ms after power-up, from rest, with the bridges braked.
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(cmds.front().q_true_rad[j] * bench::kDegPerRad, q0_deg[j], 0.01) << hal::kJointNames[j];
  }
  // The knee's counter did cross the wire's 24-bit wrap: it started 608 counts below it and
  // the knee extended (counts up) by more than that.
  const double knee_counts_per_rad = hal::encoder_counts_per_joint_rad(
      static_cast<double>(cfg.plant.encoders[1].counts_per_motor_rev), cfg.plant.robot.drives[1].gear_ratio);
  double knee_max_rad = cmds.front().q_true_rad[1];
  for (const auto& c : cmds) knee_max_rad = std::max(knee_max_rad, c.q_true_rad[1]);
  EXPECT_GT((knee_max_rad - q0_deg[1] / bench::kDegPerRad) * knee_counts_per_rad, 608.0);
  const bench::BenchTruth truth = bench::measure_against_truth(r.telemetry, cmds, protocol());
  ASSERT_EQ(truth.offsets_matching, 1);
  // Before the loop's first write: the handshake (its answers are the referencing's first
  // read), one poll per period until the last joint's sample, the loop's first read's poll.
  const auto referencing_polls = static_cast<std::size_t>(std::llround(r.referencing->t_s * r.rate_hz));
  EXPECT_EQ(truth.offset, 2 + referencing_polls) << "handshake, referencing polls, the loop's first poll";
  // Referenced to the truth: in every cycle the estimate is where the limb really was.
  const auto bound = bench::referenced_estimate_bound_deg(cfg, cmds, truth.offset);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_LE(truth.estimate_max_deg[j], bound[j]) << hal::kJointNames[j];
  // The exercise ran (4 s of sweeps plus holds, the knee to its 60 deg of flexion) and met the
  // simulation's targets against the TRUE angles (tests/closed_loop/test_world_mismatch.cpp).
  EXPECT_GT(static_cast<double>(truth.samples), 4.0 * r.rate_hz);
  EXPECT_NEAR(r.max_abs_angle_deg[1], 60.0, 1.5);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_LT(truth.rms_deg[j], 0.5) << hal::kJointNames[j];
    EXPECT_LT(truth.max_deg[j], 1.5) << hal::kJointNames[j];
  }
  std::printf("MEASURED bench off-neutral cpm-knee: referenced (joint-sensor) in %.3f s, start step deg %.4f %.4f %.4f; "
              "true tracking RMS deg %.4f %.4f %.4f, max %.4f %.4f %.4f; estimate - truth max deg %.4f %.4f %.4f "
              "(bound %.4f %.4f %.4f)\n",
              r.referencing->t_s, r.start_step_deg[0], r.start_step_deg[1], r.start_step_deg[2], truth.rms_deg[0],
              truth.rms_deg[1], truth.rms_deg[2], truth.max_deg[0], truth.max_deg[1], truth.max_deg[2],
              truth.estimate_max_deg[0], truth.estimate_max_deg[1], truth.estimate_max_deg[2], bound[0], bound[1],
              bound[2]);
}

// With the reference patient's leg the built-in gait is beyond the hip drive (29.1 V needed of
// 22.8 V in the simulation): refused by the feasibility check, before any drive is enabled.
TEST(BenchWorld, FullAmplitudeGaitIsRefusedBeforeAnythingMoves) {
  bench::EmulatorThread emu(bench::bench_emulator_config());
  const firmware::SessionResult r = firmware::run_session(bench_session("gait"));
  emu.stop();
  ASSERT_EQ(r.end, SessionEnd::kRefused) << describe(r);
  EXPECT_EQ(r.cycles, 0u);
  EXPECT_NE(r.reason.find("beyond the hip drive"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find(" V (limit "), std::string::npos) << "the voltage is what it lacks: " << r.reason;
  ASSERT_TRUE(r.referencing.has_value()) << "refused on the measured pose, after referencing";
  EXPECT_TRUE(r.referencing->ok);
  for (const auto& c : emu.drives().commands()) {
    EXPECT_EQ(c.enable_mask, 0) << "cycle " << c.cycle << ": a drive was enabled";
    EXPECT_EQ(c.max_abs_duty, 0.0f) << "cycle " << c.cycle;
  }
  std::printf("full gait on the bench: %s\n", r.reason.c_str());
}

TEST(BenchWorld, GaitAt70PercentAmplitudeCompletes) {
  const std::string gait = firmware::world_test::gait_at_amplitude(firmware::world_test::kGaitAmplitudeInWorld);
  bench::EmulatorThread emu(bench::bench_emulator_config());
  const firmware::SessionResult r = firmware::run_session(bench_session(gait));
  emu.stop();
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << describe(r);
  EXPECT_TRUE(r.faults.empty()) << describe(r);
  EXPECT_EQ(r.telemetry_dropped, 0u);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_LT(r.start_step_deg[j], 0.1) << hal::kJointNames[j];
  const bench::BenchTruth truth = bench::measure_against_truth(r.telemetry, emu.drives().commands(), protocol());
  ASSERT_EQ(truth.offsets_matching, 1);
  // 10 strides at 0.5 Hz, to the simulation's gait target against the TRUE angles.
  EXPECT_GT(static_cast<double>(truth.samples), 20.0 * r.rate_hz);
  for (std::size_t j = 0; j < 3; ++j) EXPECT_LT(truth.rms_deg[j], 1.5) << hal::kJointNames[j];
  std::printf("MEASURED bench gait x%.1f: true tracking RMS deg %.4f %.4f %.4f, max %.4f %.4f %.4f; peak A %.2f %.2f %.2f\n",
              firmware::world_test::kGaitAmplitudeInWorld, truth.rms_deg[0], truth.rms_deg[1], truth.rms_deg[2],
              truth.max_deg[0], truth.max_deg[1], truth.max_deg[2], r.peak_current_A[0], r.peak_current_A[1],
              r.peak_current_A[2]);
}

}  // namespace
}  // namespace llrr
