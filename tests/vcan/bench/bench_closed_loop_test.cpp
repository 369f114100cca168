// The firmware session with the SocketCAN backend (boards/vcan-bench/board.yaml) against the
// drive emulator over vcan, in the board's world (the nominal world: the reference patient's
// leg, counters from 0 at power-up, joint sensors on the bus): cpm-knee referenced over CAN
// and to the simulation's tracking targets against the emulator's truth, every injected
// fault detected within its documented time (hal/socketcan/README.md) with the drives
// commanded to zero and disabled and the fault latched, plus the round-trip measurement.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "firmware/app/session.h"
#include "hal/can_protocol/drive_protocol.h"
#include "hal/socketcan/frame_convert.h"
#include "tests/vcan/bench/bench_describe.h"
#include "tests/vcan/bench/bench_support.h"
#include "tests/vcan/bench/bench_truth.h"

namespace llrr {
namespace {

using firmware::FaultCode;
using firmware::SessionEnd;

constexpr int kFeedbackTimeoutCycles = 3;  // boards/vcan-bench/can.yaml feedback_timeout_cycles

firmware::SessionOptions session(double duration_s) {
  firmware::SessionOptions o;
  o.board_path = bench::kBenchBoard;
  o.exercise = "cpm-knee";
  o.controller = "computed-torque";
  o.duration_s = duration_s;
  o.plots = false;
  o.keep_telemetry = false;
  return o;
}

using bench::describe;

TEST(BenchClosedLoop, CpmKneeTracksAsInSimulation) {
  bench::Sniffer sniff;
  ASSERT_TRUE(sniff.ok());
  const tools::EmulatorConfig cfg = bench::bench_emulator_config();
  bench::EmulatorThread emu(cfg);
  firmware::SessionOptions o = session(0.0);
  o.keep_telemetry = true;
  const firmware::SessionResult r = firmware::run_session(o);
  emu.stop();
  sniff.stop();
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << describe(r);
  EXPECT_TRUE(r.faults.empty()) << describe(r);
  // Incremental counters: the joints were referenced to the JOINT_SENSOR frames first.
  ASSERT_TRUE(r.referencing.has_value());
  EXPECT_EQ(r.referencing->method, "joint-sensor");
  EXPECT_TRUE(r.referencing->ok);
  ASSERT_GT(r.tracking_samples, 4000u);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_LT(r.start_step_deg[j], 0.1) << hal::kJointNames[j];
    EXPECT_LT(r.rms_error_deg[j], 0.5) << hal::kJointNames[j];
    EXPECT_LT(r.max_error_deg[j], 1.5) << hal::kJointNames[j];
  }
  std::printf("tracking RMS deg: %.4f %.4f %.4f  max deg: %.4f %.4f %.4f\n", r.rms_error_deg[0], r.rms_error_deg[1],
              r.rms_error_deg[2], r.max_error_deg[0], r.max_error_deg[1], r.max_error_deg[2]);
  // The same targets against what the limb really did (the emulator's truth), as the
  // simulation's world tests measure them (tests/closed_loop/test_world_mismatch.cpp).
  const hal::DriveProtocol p(hal::load_can_config(LLRR_SOURCE_DIR "/boards/vcan-bench/can.yaml"));
  const auto& cmds = emu.drives().commands();
  const bench::BenchTruth truth = bench::measure_against_truth(r.telemetry, cmds, p);
  ASSERT_EQ(truth.offsets_matching, 1);
  EXPECT_EQ(truth.samples, r.tracking_samples);
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_LT(truth.rms_deg[j], 0.5) << hal::kJointNames[j];
    EXPECT_LT(truth.max_deg[j], 1.5) << hal::kJointNames[j];
  }
  std::printf("true tracking RMS deg: %.4f %.4f %.4f  max deg: %.4f %.4f %.4f; estimate - truth max deg: %.4f %.4f %.4f\n",
              truth.rms_deg[0], truth.rms_deg[1], truth.rms_deg[2], truth.max_deg[0], truth.max_deg[1],
              truth.max_deg[2], truth.estimate_max_deg[0], truth.estimate_max_deg[1], truth.estimate_max_deg[2]);

  // Every command the loop sent was answered in lockstep: emulator cycles = loop cycles + the
  // handshake command (whose answers the referencing's first read takes) + the referencing's
  // polls (one per period until the last joint's sample: t_s x rate of them) + the loop's
  // first read's poll + the shutdown commands (1 zero-duty + >= 1 disable).
  const auto referencing_polls = static_cast<std::uint64_t>(std::llround(r.referencing->t_s * r.rate_hz));
  EXPECT_EQ(truth.offset, 2 + referencing_polls) << "handshake, referencing polls, the loop's first poll";
  EXPECT_GE(cmds.size(), r.cycles + 4 + referencing_polls);
  EXPECT_LE(cmds.size(), r.cycles + 6 + referencing_polls);
  EXPECT_EQ(emu.drives().stats().feedback_sent, 3 * cmds.size());

  // Round trips from the sniffer's kernel timestamps: command -> last of its three answers.
  std::vector<double> rtt_us;
  hal::TimeNs cmd_t = 0, first_cmd = 0, last_cmd = 0;
  int answers = 0;
  std::uint8_t seq = 0;
  std::uint64_t n_cmd = 0;
  for (const hal::RawCanFrame& raw : sniff.frames()) {
    hal::DecodedFrame d;
    if (p.decode(hal::to_can_frame(raw), d) != hal::DecodeResult::kOk) continue;
    if (d.type.kind == hal::FrameKind::kCommand) {
      cmd_t = raw.rx_time_ns;
      if (first_cmd == 0) first_cmd = cmd_t;
      last_cmd = cmd_t;
      seq = d.command.sequence;
      answers = 0;
      ++n_cmd;
    } else if (d.type.kind == hal::FrameKind::kFeedback && d.feedback.sequence == seq && cmd_t != 0) {
      if (++answers == 3) rtt_us.push_back(static_cast<double>(raw.rx_time_ns - cmd_t) * 1e-3);
    }
  }
  ASSERT_GT(rtt_us.size(), 4000u);
  std::sort(rtt_us.begin(), rtt_us.end());
  const double p50 = rtt_us[rtt_us.size() / 2], p99 = rtt_us[rtt_us.size() * 99 / 100];
  const double rate_hz = static_cast<double>(n_cmd - 1) / (static_cast<double>(last_cmd - first_cmd) * 1e-9);
  std::printf("MEASURED vcan round trip (command -> 3rd feedback, kernel rx stamps, %zu cycles): p50 %.0f us, "
              "p99 %.0f us, max %.0f us; achieved loop rate %.1f Hz (virtual time, flat out); sniffer overflows %llu\n",
              rtt_us.size(), p50, p99, rtt_us.back(), rate_hz, static_cast<unsigned long long>(sniff.overflows()));
  RecordProperty("rtt_p50_us", std::to_string(p50));
  RecordProperty("rtt_p99_us", std::to_string(p99));
  RecordProperty("loop_rate_hz", std::to_string(rate_hz));
}

// The first command cycle at or after `from` whose enable bits are low for every joint in
// `cut_mask` (all three: also at zero duty), checking every later one stays so (the fault is
// latched). 0 when there is none.
std::uint64_t first_disabled_cycle(const std::vector<tools::CommandRecord>& cmds, std::uint64_t from,
                                   std::uint8_t cut_mask = 0x7) {
  std::uint64_t found = 0;
  for (const auto& c : cmds) {
    if (c.cycle < from) continue;
    const bool off = (c.enable_mask & cut_mask) == 0 && (cut_mask != 0x7 || c.max_abs_duty == 0.0f);
    if (found == 0 && off) found = c.cycle;
    if (found != 0) {
      EXPECT_TRUE(off) << "cycle " << c.cycle << " re-enabled after the fault";
    }
  }
  return found;
}

// The joints the faults of the first fault's cycle remove power from (firmware/safety/README.md):
// the joint of each joint-scope code, all three for any other code.
std::uint8_t cut_mask_of(const firmware::SessionResult& r) {
  if (r.faults.empty()) return 0x7;
  std::uint8_t mask = 0;
  for (const firmware::SessionFault& f : r.faults) {
    if (f.t_s > r.faults.front().t_s + 1e-9) break;
    const bool joint_scope = firmware::fault_scope(f.code) == firmware::FaultScope::kFaultyJoint && f.joint >= 0;
    mask = static_cast<std::uint8_t>(mask | (joint_scope ? (1u << f.joint) : 0x7u));
  }
  return mask;
}

std::uint8_t enable_mask_at(const std::vector<tools::CommandRecord>& cmds, std::uint64_t cycle) {
  for (const auto& c : cmds) {
    if (c.cycle == cycle) return c.enable_mask;
  }
  return 0;
}

bool enabled_at(const std::vector<tools::CommandRecord>& cmds, std::uint64_t cycle) {
  for (const auto& c : cmds) {
    if (c.cycle == cycle) return c.enable_mask == 0x7;
  }
  return false;
}

struct FaultCase {
  const char* name;
  void (*plan)(tools::FaultPlan&);
  std::set<FaultCode> codes;  // the latched fault must be one of these
  int joint;                  // -1: any
  int max_cycles;             // documented: injection -> disabled command, in command cycles
};

constexpr double kInjectT = 0.6;  // s of emulated time: the exercise is running by then

void run_fault_case(const FaultCase& fc, firmware::SessionResult* result = nullptr) {
  tools::EmulatorConfig cfg = bench::bench_emulator_config();
  fc.plan(cfg.faults);
  bench::EmulatorThread emu(cfg);
  const firmware::SessionResult r = firmware::run_session(session(1.2));
  emu.stop();
  if (result != nullptr) *result = r;
  ASSERT_EQ(r.end, SessionEnd::kFault) << describe(r);
  EXPECT_EQ(r.final_state, firmware::SafetyState::kFault) << "latched";
  ASSERT_FALSE(r.faults.empty());
  EXPECT_TRUE(fc.codes.count(r.faults.front().code) == 1) << describe(r);
  if (fc.joint >= 0) {
    EXPECT_EQ(r.faults.front().joint, fc.joint) << describe(r);
  }
  const auto& inj = emu.drives().injections();
  ASSERT_FALSE(inj.empty());
  const std::uint64_t n = inj.front().cycle;
  const auto& cmds = emu.drives().commands();
  ASSERT_TRUE(enabled_at(cmds, n)) << "the fault must hit a running session (cycle " << n << ")";
  const std::uint8_t cut = cut_mask_of(r);
  const std::uint64_t off = first_disabled_cycle(cmds, n, cut);
  ASSERT_NE(off, 0u) << "drives never commanded off";
  EXPECT_LE(off - n, static_cast<std::uint64_t>(fc.max_cycles)) << describe(r);
  // A joint-scope cut leaves the other joints powered: they stop and hold.
  if (cut != 0x7) {
    EXPECT_EQ(enable_mask_at(cmds, off), 0x7 & ~cut) << "the healthy joints hold at the cut";
  }
  std::printf("%s: injected at cycle %llu, drives commanded off at cycle %llu (+%llu cycles = %.1f ms); %s\n", fc.name,
              static_cast<unsigned long long>(n), static_cast<unsigned long long>(off),
              static_cast<unsigned long long>(off - n), static_cast<double>(off - n) * 1e3 / cfg.rate_hz,
              describe(r).c_str());
}

const std::set<FaultCode> kSilentCodes{FaultCode::kDriveFault, FaultCode::kStaleFeedback};

TEST(BenchFaults, OneDriveSilent) {
  run_fault_case({"knee silent", [](tools::FaultPlan& p) { p.silence.push_back(tools::parse_joint_at("knee@0.6", false, false)); },
                  kSilentCodes, 1, kFeedbackTimeoutCycles});
}

TEST(BenchFaults, BusSilent) {
  run_fault_case({"bus silent", [](tools::FaultPlan& p) { p.stop_answering_s = kInjectT; }, kSilentCodes, -1,
                  kFeedbackTimeoutCycles});
}

TEST(BenchFaults, DriveFault) {
  run_fault_case({"ankle drive fault",
                  [](tools::FaultPlan& p) { p.drive_faults.push_back(tools::parse_joint_at("ankle@0.6", true, false)); },
                  {FaultCode::kDriveFault}, 2, 1});
}

// The bench board has joint sensors: a motor-encoder jump names the failed channel, so the knee
// is held with power on its joint sensor (category 2) and nothing is cut (firmware/safety/
// README.md, "Holding on the healthy channel"): every enable bit stays high through the stop
// and the hold that follows, until the session's observation ends.
TEST(BenchFaults, EncoderGlitchHoldsTheKneeOnItsJointSensor) {
  tools::EmulatorConfig cfg = bench::bench_emulator_config();
  cfg.faults.encoder_glitches.push_back(tools::parse_joint_at("knee@0.6", true, true));
  bench::EmulatorThread emu(cfg);
  const firmware::SessionResult r = firmware::run_session(session(1.2));
  emu.stop();
  ASSERT_EQ(r.end, SessionEnd::kFault) << describe(r);
  ASSERT_FALSE(r.faults.empty());
  EXPECT_EQ(r.faults.front().code, FaultCode::kEncoderJump) << describe(r);
  EXPECT_EQ(r.faults.front().joint, 1) << describe(r);
  EXPECT_EQ(r.faults.front().category, firmware::StopCategory::k2) << describe(r);
  EXPECT_EQ(r.faults.front().diagnosis, firmware::ChannelDiagnosis::kMotorEncoderJump) << describe(r);
  const auto& inj = emu.drives().injections();
  ASSERT_FALSE(inj.empty());
  const std::uint64_t n = inj.front().cycle;
  const auto& cmds = emu.drives().commands();
  ASSERT_TRUE(enabled_at(cmds, n)) << "the fault must hit a running session (cycle " << n << ")";
  // Longer than the controlled stop (stop_time_s 0.35 s at 1 kHz): the hold that follows it.
  const std::uint64_t held_cycles = 400;
  std::uint64_t seen = 0;
  for (const auto& c : cmds) {
    if (c.cycle < n || c.cycle >= n + held_cycles) continue;
    ++seen;
    EXPECT_EQ(c.enable_mask, 0x7) << "cycle " << c.cycle << ": a joint was let go";
  }
  EXPECT_GE(seen, held_cycles / 2) << "too few commands after the glitch";
  std::printf("knee encoder glitch: injected at cycle %llu, every drive enabled through cycle %llu; %s\n",
              static_cast<unsigned long long>(n), static_cast<unsigned long long>(n + held_cycles - 1), describe(r).c_str());
}

// The drives' logic loses power (llrr-drive-emu --no-ack): nothing answers and the controller's
// interface reports every command unacknowledged: fault 35 no-drive-on-bus within the feedback
// timeout.
TEST(BenchFaults, NoAckWhenTheDrivesLoseLogicPower) {
  firmware::SessionResult r;
  // The drives are lost at the same read (drive-fault); no-drive-on-bus must be among them.
  run_fault_case({"no-ack", [](tools::FaultPlan& p) { p.no_ack_s = kInjectT; },
                  {FaultCode::kNoDriveOnBus, FaultCode::kDriveFault}, -1, kFeedbackTimeoutCycles},
                 &r);
  EXPECT_TRUE(std::any_of(r.faults.begin(), r.faults.end(),
                          [](const auto& f) { return f.code == FaultCode::kNoDriveOnBus; }))
      << describe(r);
  ASSERT_TRUE(r.can.has_value());
  EXPECT_GT(r.can->err_no_ack, 0u);
}

// One drive's CAN controller goes bus-off (--bus-off): for the bus it is silent.
TEST(BenchFaults, OneDriveBusOff) {
  run_fault_case({"knee bus-off",
                  [](tools::FaultPlan& p) { p.bus_offs.push_back(tools::parse_joint_at("knee@0.6", true, false)); },
                  kSilentCodes, 1, kFeedbackTimeoutCycles});
}

// A burst of error-passive reports (--error-passive) while every frame still gets through:
// advisories counted in the session's can block, the bus state back to error-active, no fault.
TEST(BenchFaults, ErrorPassiveBurstIsAnAdvisory) {
  tools::EmulatorConfig cfg = bench::bench_emulator_config();
  tools::parse_error_passive("0.6:25", cfg.faults);
  bench::EmulatorThread emu(cfg);
  const firmware::SessionResult r = firmware::run_session(session(1.2));
  emu.stop();
  ASSERT_EQ(r.end, SessionEnd::kCompleted) << describe(r);
  ASSERT_TRUE(r.can.has_value());
  EXPECT_EQ(r.can->err_passive, 25u);
  EXPECT_EQ(r.can->max_tx_error_count, 130);
  EXPECT_EQ(r.can->worst_bus_state, hal::CanBusState::kPassive);
  EXPECT_EQ(r.can->bus_state, hal::CanBusState::kActive) << "recovered";
  EXPECT_EQ(emu.drives().stats().error_frames, 26u);
  std::printf("MEASURED error-passive burst: %llu reports counted, worst state %s, session %s\n",
              static_cast<unsigned long long>(r.can->err_passive), hal::can_bus_state_name(r.can->worst_bus_state),
              describe(r).c_str());
}

// A drive whose heartbeat stops while it keeps answering every command is lost all the same:
// the controller's heartbeat consumer (can.yaml heartbeat_consumer_ms) drops its ready/enabled
// status and the supervisor's drive-fault disables the drives. Measured on the wall clock,
// from the kernel stamps of the knee's last heartbeat and of the first disabled command: never
// before the consumer time has passed, and within it plus the reads' scheduling.
TEST(BenchFaults, HeartbeatStopsWhileTheDriveStillAnswers) {
  const hal::CanConfig can = hal::load_can_config(LLRR_SOURCE_DIR "/boards/vcan-bench/can.yaml");
  ASSERT_GT(can.heartbeat_consumer_ms, can.heartbeat_period_ms);
  bench::Sniffer sniff;
  ASSERT_TRUE(sniff.ok());
  tools::EmulatorConfig cfg = bench::bench_emulator_config();
  cfg.faults.heartbeat_stops.push_back(tools::parse_joint_at("knee@0.6", true, false));
  bench::EmulatorThread emu(cfg);
  const firmware::SessionResult r = firmware::run_session(session(3.0));
  emu.stop();
  sniff.stop();
  ASSERT_EQ(r.end, SessionEnd::kFault) << describe(r);
  ASSERT_FALSE(r.faults.empty());
  EXPECT_EQ(r.faults.front().code, FaultCode::kDriveFault) << describe(r);
  EXPECT_EQ(r.faults.front().joint, 1) << describe(r);
  hal::TimeNs last_hb = 0, off = 0;
  for (const hal::RawCanFrame& f : sniff.frames()) {
    if (!f.error && f.id == can.drives[1].heartbeat_id) last_hb = f.rx_time_ns;
  }
  // The first disabled command after the knee's heartbeat went quiet for good.
  for (const hal::RawCanFrame& f : sniff.frames()) {
    // The knee's enable bit low: its drive is cut (a joint-scope fault; the others hold).
    if (!f.error && off == 0 && f.id == can.command_id && f.len == 8 && (f.data[6] & 0x2u) == 0 &&
        f.rx_time_ns > last_hb) {
      off = f.rx_time_ns;
    }
  }
  ASSERT_NE(last_hb, 0);
  ASSERT_NE(off, 0) << "no disabled command after the knee's last heartbeat";
  const double delay_ms = 1e-6 * static_cast<double>(off - last_hb);
  EXPECT_GE(delay_ms, can.heartbeat_consumer_ms - 1.0) << "lost before the consumer time passed";
  EXPECT_LE(delay_ms, can.heartbeat_consumer_ms + 150.0);
  // The knee answered every command up to the one that disabled it: only its heartbeat failed.
  const auto& cmds = emu.drives().commands();
  std::uint64_t knee_missing = 0;
  for (const auto& c : cmds) {
    if (c.enable_mask != 0 && (c.sent_mask & 2u) == 0) ++knee_missing;
  }
  EXPECT_EQ(knee_missing, 0u);
  std::printf("MEASURED heartbeat consumer: knee's last heartbeat -> first command with the knee disabled %.1f ms (consumer %d ms, "
              "producer %d ms); %s\n",
              delay_ms, can.heartbeat_consumer_ms, can.heartbeat_period_ms, describe(r).c_str());
}

// Random feedback loss: isolated drops are survived; the first run of N drops in a row on
// one drive (N = feedback_timeout_cycles) is a fault within N cycles of that run's start.
TEST(BenchFaults, FeedbackLoss) {
  tools::EmulatorConfig cfg = bench::bench_emulator_config();
  tools::parse_drop("30@0.6", cfg.faults);
  cfg.faults.seed = 7;
  bench::EmulatorThread emu(cfg);
  const firmware::SessionResult r = firmware::run_session(session(1.2));
  emu.stop();
  ASSERT_EQ(r.end, SessionEnd::kFault) << describe(r);
  EXPECT_EQ(r.final_state, firmware::SafetyState::kFault);
  ASSERT_FALSE(r.faults.empty());
  EXPECT_TRUE(kSilentCodes.count(r.faults.front().code) == 1) << describe(r);
  const auto& cmds = emu.drives().commands();
  std::uint64_t first_drop = 0, run_start = 0;
  std::array<int, 3> run{};
  for (const auto& c : cmds) {
    for (std::size_t j = 0; j < 3; ++j) {
      if (c.dropped_mask & (1u << j)) {
        if (first_drop == 0) first_drop = c.cycle;
        if (++run[j] == kFeedbackTimeoutCycles && run_start == 0) run_start = c.cycle - kFeedbackTimeoutCycles + 1;
      } else {
        run[j] = 0;
      }
    }
    if (run_start != 0) break;
  }
  ASSERT_NE(run_start, 0u) << "30% drops should give a run of 3 well within the session";
  ASSERT_TRUE(enabled_at(cmds, first_drop));
  const std::uint64_t off = first_disabled_cycle(cmds, first_drop, cut_mask_of(r));
  ASSERT_NE(off, 0u);
  EXPECT_LE(off, run_start + kFeedbackTimeoutCycles) << describe(r);
  std::uint64_t dropped_before = 0;
  for (const auto& c : cmds) {
    if (c.cycle < run_start) {
      dropped_before += static_cast<std::uint64_t>(__builtin_popcount(c.dropped_mask));
    }
  }
  std::printf("feedback loss: first drop at cycle %llu (%llu answers dropped before the first run of %d), run from "
              "cycle %llu, drives off at cycle %llu; %s\n",
              static_cast<unsigned long long>(first_drop), static_cast<unsigned long long>(dropped_before),
              kFeedbackTimeoutCycles, static_cast<unsigned long long>(run_start), static_cast<unsigned long long>(off),
              describe(r).c_str());
}

// The e-stop as the robot reports it: the drives' STO inputs open (the emulator's --estop,
// the plant's e-stop hook) and every feedback carries status_sto. The firmware's fault 50
// must end the session within one cycle of the first such frame: measured from the records
// (the sniffer's first STO feedback, the emulator's command records, the session telemetry).
TEST(BenchFaults, EstopViaTheDriveStatusBit) {
  bench::Sniffer sniff;
  ASSERT_TRUE(sniff.ok());
  tools::EmulatorConfig cfg = bench::bench_emulator_config();
  cfg.faults.estop_s = kInjectT;
  bench::EmulatorThread emu(cfg);
  firmware::SessionOptions o = session(1.2);
  o.keep_telemetry = true;
  const firmware::SessionResult r = firmware::run_session(o);
  emu.stop();
  sniff.stop();
  ASSERT_EQ(r.end, SessionEnd::kFault) << describe(r);
  EXPECT_EQ(r.final_state, firmware::SafetyState::kFault) << "latched";
  ASSERT_FALSE(r.faults.empty());
  bool estop_first = false;
  for (const auto& f : r.faults) {
    estop_first = estop_first || (f.code == FaultCode::kEstop && f.t_s == r.faults.front().t_s);
  }
  EXPECT_TRUE(estop_first) << "fault 50 among the first faults: " << describe(r);

  // The frame: the first feedback on the bus with status_sto, and the command it answers.
  const hal::DriveProtocol p(hal::load_can_config(LLRR_SOURCE_DIR "/boards/vcan-bench/can.yaml"));
  int sto_sequence = -1;
  for (const hal::RawCanFrame& raw : sniff.frames()) {
    hal::DecodedFrame d;
    if (p.decode(hal::to_can_frame(raw), d) != hal::DecodeResult::kOk || d.type.kind != hal::FrameKind::kFeedback) continue;
    if (d.feedback.status & hal::status::kSafeTorqueOff) {
      sto_sequence = d.feedback.sequence;
      break;
    }
  }
  ASSERT_GE(sto_sequence, 0) << "no feedback with status_sto on the bus";
  const auto& inj = emu.drives().injections();
  ASSERT_EQ(inj.size(), 1u);
  const std::uint64_t n = inj.front().cycle;
  const auto& cmds = emu.drives().commands();
  ASSERT_TRUE(enabled_at(cmds, n)) << "the e-stop must hit a running session (cycle " << n << ")";
  std::uint64_t frame_cycle = 0;
  for (const auto& c : cmds) {
    if (c.cycle >= n - 1 && c.sequence == sto_sequence) frame_cycle = c.cycle;
    if (frame_cycle != 0) break;
  }
  EXPECT_EQ(frame_cycle, n) << "the answers of the e-stop's cycle are the first to carry status_sto";
  const std::uint64_t off = first_disabled_cycle(cmds, n);
  ASSERT_NE(off, 0u) << "drives never commanded off";
  EXPECT_LE(off - frame_cycle, 1u) << "the next command is the disabled one: " << describe(r);

  // The session's side: the record whose read took that frame is the one that latched fault 50.
  const std::uint32_t estop_bit = firmware::fault_bit(FaultCode::kEstop);
  std::size_t seen = 0, faulted = 0;
  for (std::size_t i = 0; i < r.telemetry.size() && (seen == 0 || faulted == 0); ++i) {
    const auto& rec = r.telemetry[i];
    bool sto = false;
    for (std::uint16_t st : rec.drive_status) sto = sto || (st & hal::status::kSafeTorqueOff) != 0;
    if (sto && seen == 0) seen = i + 1;
    if ((rec.fault_bits & estop_bit) != 0 && faulted == 0) faulted = i + 1;
  }
  ASSERT_NE(seen, 0u) << "no record shows status_sto";
  ASSERT_NE(faulted, 0u) << "no record latched fault 50";
  EXPECT_GE(faulted, seen);
  EXPECT_LE(faulted - seen, 1u) << "fault 50 within one cycle of the frame";
  std::printf("estop via status_sto: injected at emulator cycle %llu, first STO feedback answers cycle %llu "
              "(sequence %d), drives commanded off at cycle %llu (+%llu); session records: STO read in record %zu "
              "(t = %.3f s), fault 50 latched in record %zu (+%zu cycles); %s\n",
              static_cast<unsigned long long>(n), static_cast<unsigned long long>(frame_cycle), sto_sequence,
              static_cast<unsigned long long>(off), static_cast<unsigned long long>(off - frame_cycle), seen - 1,
              r.telemetry[seen - 1].t_s, faulted - 1, faulted - seen, describe(r).c_str());
}

}  // namespace
}  // namespace llrr
