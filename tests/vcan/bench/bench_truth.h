#pragma once
// The firmware's session on the bench, measured against the emulator's ground truth: every
// command the drives answered records the plant's TRUE joint angles at the end of its period
// (tools::CommandRecord::q_true_rad), where the answers sampled it. Pairing the session's
// telemetry with those records gives the tracking error against what the limb really did and
// the firmware's estimate against the truth, as the closed-loop tests in the worlds measure
// them in-process (tests/closed_loop/world_support.h), here across the bus.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <vector>

#include "firmware/safety/supervisor.h"
#include "firmware/telemetry/telemetry_record.h"
#include "hal/can_protocol/drive_protocol.h"
#include "hal/plant/plant_hardware.h"
#include "host_tools/drive_emu/emulated_drives.h"
#include "hal/angle_counts.h"

namespace llrr::bench {

inline constexpr double kDegPerRad = 180.0 / std::numbers::pi;

struct BenchTruth {
  // Telemetry record i wrote the command the emulator answered as commands()[i + offset]; the
  // commands before (offset of them) are the handshake and the referencing and first-read
  // polls. Record i's read took the answers to commands()[i + offset - 1].
  std::size_t offset = 0;
  int offsets_matching = 0;  // how many offsets pair every record with a command (1 when sound)
  std::vector<std::array<double, 3>> q_true_rad;  // per record: the truth its read sampled
  // Reference minus TRUE angle over the RUNNING and STOPPING records (the cycles the
  // firmware's own statistics use).
  std::array<double, 3> rms_deg{}, max_deg{};
  std::size_t samples = 0;
  // |estimated - true angle| over every record.
  std::array<double, 3> estimate_max_deg{};
};

// Pairs by the duty: each record's duty, quantised as the wire carries it, must equal the
// duty the emulator received in the command it answered, for every record at one offset.
inline BenchTruth measure_against_truth(const std::vector<firmware::TelemetryRecord>& telemetry,
                                        const std::vector<tools::CommandRecord>& commands,
                                        const hal::DriveProtocol& protocol) {
  BenchTruth t;
  std::vector<std::array<float, 3>> sent(telemetry.size());
  for (std::size_t i = 0; i < telemetry.size(); ++i) {
    hal::Command c;
    for (std::size_t j = 0; j < 3; ++j) c.joints[j].duty = telemetry[i].duty[j];
    hal::CanFrame f;
    hal::CommandMessage m;
    EXPECT_EQ(protocol.encode_command(c, 0, f), hal::EncodeResult::kOk);
    EXPECT_EQ(protocol.decode_command(f, m), hal::DecodeResult::kOk);
    for (std::size_t j = 0; j < 3; ++j) sent[i][j] = m.command.joints[j].duty;
  }
  if (telemetry.empty() || commands.size() <= telemetry.size()) {
    ADD_FAILURE() << "fewer commands answered (" << commands.size() << ") than records (" << telemetry.size() << ")";
    return t;
  }
  for (std::size_t k = 1; k + telemetry.size() <= commands.size(); ++k) {
    bool all = true;
    for (std::size_t i = 0; i < telemetry.size() && all; ++i) all = sent[i] == commands[i + k].duty;
    if (!all) continue;
    if (t.offsets_matching++ == 0) t.offset = k;
  }
  EXPECT_EQ(t.offsets_matching, 1) << "the telemetry pairs with the emulator's commands at exactly one offset";
  if (t.offsets_matching == 0) return t;
  std::array<double, 3> sum{};
  for (std::size_t i = 0; i < telemetry.size(); ++i) {
    const std::array<double, 3>& q = commands[i + t.offset - 1].q_true_rad;
    t.q_true_rad.push_back(q);
    const firmware::TelemetryRecord& rec = telemetry[i];
    for (std::size_t j = 0; j < 3; ++j) {
      t.estimate_max_deg[j] = std::max(t.estimate_max_deg[j], std::fabs(rec.q_rad[j] - q[j]) * kDegPerRad);
    }
    const auto s = static_cast<firmware::SafetyState>(rec.state);
    if (s != firmware::SafetyState::kRunning && s != firmware::SafetyState::kStopping) continue;
    ++t.samples;
    for (std::size_t j = 0; j < 3; ++j) {
      const double e = (rec.q_ref_rad[j] - q[j]) * kDegPerRad;
      sum[j] += e * e;
      t.max_deg[j] = std::max(t.max_deg[j], std::fabs(e));
    }
  }
  for (std::size_t j = 0; j < 3 && t.samples > 0; ++j) t.rms_deg[j] = std::sqrt(sum[j] / static_cast<double>(t.samples));
  return t;
}

// How far the estimate may be from the truth once the joints are referenced: half a count of
// the joint sensor (the referencing sample's rounding), one motor count, and the motion
// between the instant the referencing sample was taken and the encoder sample it was paired
// with. The plant samples each joint sensor every 5 ms on its own schedule and the drive sends
// the latest sample on the sequence's schedule, so the pair may be up to 4 periods apart: the
// truth's largest 4-period motion from power-up (the start pose) over the commands before
// the loop (handshake and referencing polls) bounds that, per joint.
inline std::array<double, 3> referenced_estimate_bound_deg(const tools::EmulatorConfig& cfg,
                                                           const std::vector<tools::CommandRecord>& commands,
                                                           std::size_t before) {
  const sim::Vec3 q0 = hal::start_pose_rad(cfg.plant);
  std::array<double, 3> b{};
  for (std::size_t j = 0; j < 3; ++j) {
    std::vector<double> q{q0[static_cast<Eigen::Index>(j)]};
    for (std::size_t c = 0; c < std::min(before, commands.size()); ++c) q.push_back(commands[c].q_true_rad[j]);
    double motion = 0.0;
    for (std::size_t c = 4; c < q.size(); ++c) motion = std::max(motion, std::fabs(q[c] - q[c - 4]));
    const int bits = cfg.plant.world ? cfg.plant.world->joint_sensors[j].bits : 14;
    const double sensor_rad = hal::rad_per_count(hal::joint_sensor_counts_per_rev(bits));
    const double count_rad = hal::encoder_rad_per_count(static_cast<double>(cfg.plant.encoders[j].counts_per_motor_rev),
                                                        cfg.plant.robot.drives[j].gear_ratio);
    b[j] = (0.5 * sensor_rad + count_rad + motion) * kDegPerRad + 1e-9;
  }
  return b;
}

}  // namespace llrr::bench
