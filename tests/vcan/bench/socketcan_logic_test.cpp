// The SocketCAN backend's bookkeeping (FeedbackTracker) and the drive emulator's core
// (EmulatedDrives), frame by frame, without a socket: these run on any host.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>
#include <vector>

#include "firmware/app/backend_factory.h"
#include "firmware/config/board_config.h"
#include "hal/can_protocol/emcy_codes.h"
#include "hal/can_protocol/sequence.h"
#include "hal/socketcan/feedback_tracker.h"
#include "host_tools/drive_emu/emulator_config.h"
#include "sim/world/world_yaml.h"
#include "tests/closed_loop/world_support.h"
#include "tests/vcan/bench/bench_support.h"

namespace llrr {
namespace {

using hal::FeedbackMessage;
using hal::FeedbackTracker;
using hal::Joint;

FeedbackMessage answer(Joint j, std::uint8_t seq, std::int32_t counts = 100) {
  FeedbackMessage m;
  m.joint = j;
  m.sequence = seq;
  m.encoder_counts = counts;
  m.status = hal::status::kReady;
  return m;
}

void answer_all(FeedbackTracker& t, std::uint8_t seq) {
  for (Joint j : {Joint::kHip, Joint::kKnee, Joint::kAnkle}) t.on_feedback(answer(j, seq), 1);
}

TEST(FeedbackTracker, FreshOnlyForTheLatestCommandAndOncePerRead) {
  FeedbackTracker t(3);
  t.command_sent(7);
  answer_all(t, 7);
  EXPECT_TRUE(t.all_answered());
  hal::Feedback fb;
  EXPECT_EQ(t.close_read(1000, fb), 3);
  EXPECT_TRUE(fb.joints[1].fresh);
  EXPECT_EQ(fb.joints[1].sample_time_ns, 1000);
  // The same frame again is a duplicate, an answer to 7 after 8 went out is stale.
  t.on_feedback(answer(Joint::kKnee, 7), 2);
  t.command_sent(8);
  t.on_feedback(answer(Joint::kHip, 6), 2);
  EXPECT_EQ(t.stats().duplicate, 1u);
  EXPECT_EQ(t.stats().stale, 1u);
  EXPECT_EQ(t.close_read(2000, fb), 0);
  EXPECT_FALSE(fb.joints[0].fresh);
  EXPECT_EQ(fb.joints[0].sample_time_ns, 1000) << "a missed sample keeps its old time";
}

TEST(FeedbackTracker, DriveIsLostAfterTimeoutCyclesAndRecovers) {
  FeedbackTracker t(3);
  hal::Feedback fb;
  t.command_sent(1);
  answer_all(t, 1);
  t.close_read(0, fb);
  for (std::uint8_t k = 2; k <= 4; ++k) {
    t.command_sent(k);
    t.on_feedback(answer(Joint::kHip, k), 0);
    t.on_feedback(answer(Joint::kAnkle, k), 0);  // knee silent
    t.close_read(k, fb);
    const bool lost = k == 4;
    EXPECT_EQ(t.lost(1), lost) << "after " << (k - 1) << " misses";
    EXPECT_EQ((fb.joints[1].status & hal::status::kReady) == 0, lost);
    EXPECT_NE(fb.joints[0].status & hal::status::kReady, 0);
  }
  EXPECT_EQ(t.stats().timeouts, 1u);
  t.command_sent(5);
  answer_all(t, 5);
  t.close_read(5, fb);
  EXPECT_FALSE(t.lost(1));
  EXPECT_NE(fb.joints[1].status & hal::status::kReady, 0);
}

TEST(FeedbackTracker, EmcyFaultsShowUntilErrorReset) {
  FeedbackTracker t(3);
  hal::Feedback fb;
  hal::EmcyMessage e;
  e.joint = Joint::kAnkle;
  e.faults = hal::drive_fault::kInternal;
  t.on_emcy(e);
  t.command_sent(1);
  answer_all(t, 1);  // the feedback itself still says no fault
  t.close_read(0, fb);
  EXPECT_EQ(fb.joints[2].faults, hal::drive_fault::kInternal);
  EXPECT_NE(fb.joints[2].status & hal::status::kFault, 0);
  e.faults = 0;
  t.on_emcy(e);
  t.command_sent(2);
  answer_all(t, 2);
  t.close_read(1, fb);
  EXPECT_EQ(fb.joints[2].faults, 0);
}

TEST(FeedbackTracker, EncoderCountsFollowTheirWrapAt24Bits) {
  FeedbackTracker t(3);
  hal::Feedback fb;
  t.command_sent(1);
  t.on_feedback(answer(Joint::kHip, 1, 0x7FFFF0), 0);  // wire values are 24-bit, sign-extended
  t.close_read(0, fb);
  t.command_sent(2);
  t.on_feedback(answer(Joint::kHip, 2, -0x800000 + 0x10), 0);  // +0x20 counts across the wrap
  t.close_read(1, fb);
  EXPECT_EQ(fb.joints[0].encoder_counts, 0x7FFFF0 + 0x20);
}

TEST(FeedbackTracker, HeartbeatOutsideOperationalMeansNotFollowing) {
  FeedbackTracker t(3);
  t.require_operational(true);
  hal::Feedback fb;
  t.on_heartbeat({Joint::kHip, hal::NmtState::kOperational});
  t.on_heartbeat({Joint::kKnee, hal::NmtState::kOperational});
  t.on_heartbeat({Joint::kAnkle, hal::NmtState::kPreOperational});
  t.command_sent(1);
  answer_all(t, 1);
  t.close_read(0, fb);
  EXPECT_NE(fb.joints[0].status & hal::status::kReady, 0);
  EXPECT_EQ(fb.joints[2].status & hal::status::kReady, 0);
}

// The heartbeat consumer: a drive whose last heartbeat is older than the consumer time is not
// followed (ready/enabled dropped) even though it answers; a new heartbeat brings it back.
TEST(FeedbackTracker, AStoppedHeartbeatLosesTheDriveThatStillAnswers) {
  FeedbackTracker t(3);
  t.require_operational(true);
  t.set_heartbeat_consumer(250'000'000);
  hal::Feedback fb;
  for (Joint j : {Joint::kHip, Joint::kKnee, Joint::kAnkle}) t.on_heartbeat({j, hal::NmtState::kOperational}, 1'000'000'000);
  t.on_heartbeat({Joint::kHip, hal::NmtState::kOperational}, 1'200'000'000);
  t.on_heartbeat({Joint::kAnkle, hal::NmtState::kOperational}, 1'200'000'000);
  t.check_heartbeats(1'250'000'000);  // exactly the consumer time since the knee's: not yet
  EXPECT_FALSE(t.heartbeat_lost(1));
  t.check_heartbeats(1'250'000'001);
  EXPECT_TRUE(t.heartbeat_lost(1));
  EXPECT_FALSE(t.heartbeat_lost(0));
  t.command_sent(1);
  answer_all(t, 1);
  EXPECT_EQ(t.close_read(0, fb), 3) << "its answers are still fresh";
  EXPECT_EQ(fb.joints[1].status & hal::status::kReady, 0) << "but it is not followed";
  EXPECT_NE(fb.joints[0].status & hal::status::kReady, 0);
  EXPECT_EQ(t.stats().heartbeat_timeouts, 1u);
  t.check_heartbeats(1'400'000'000);
  EXPECT_EQ(t.stats().heartbeat_timeouts, 1u) << "counted once per loss";
  t.on_heartbeat({Joint::kKnee, hal::NmtState::kOperational}, 1'410'000'000);
  t.check_heartbeats(1'420'000'000);
  t.command_sent(2);
  answer_all(t, 2);
  t.close_read(1, fb);
  EXPECT_NE(fb.joints[1].status & hal::status::kReady, 0);
}

hal::JointSensorMessage sensor(Joint j, std::uint8_t seq, std::uint16_t raw, bool ok = true) {
  hal::JointSensorMessage m;
  m.joint = j;
  m.sequence = seq;
  m.raw = raw;
  m.ok = ok;
  return m;
}

TEST(FeedbackTracker, JointSensorIsFreshOnlyWhenSampledAtTheLatestCommand) {
  FeedbackTracker t(3, 5);
  hal::Feedback fb;
  t.command_sent(10);  // 10 % 5 = 0: the hip's joint sensor is due
  answer_all(t, 10);
  EXPECT_FALSE(t.all_answered()) << "the due joint-sensor frame is still missing";
  t.on_joint_sensor(sensor(Joint::kHip, 10, 1234));
  EXPECT_TRUE(t.all_answered());
  EXPECT_EQ(t.close_read(1000, fb), 3);
  EXPECT_TRUE(fb.joints[0].joint_sensor_fresh);
  EXPECT_EQ(fb.joints[0].joint_sensor_raw, 1234);
  EXPECT_TRUE(fb.joints[0].joint_sensor_ok);
  EXPECT_EQ(fb.joints[0].joint_sensor_time_ns, 1000);
  EXPECT_FALSE(fb.joints[1].joint_sensor_fresh);
  EXPECT_FALSE(fb.joints[2].joint_sensor_fresh);

  t.command_sent(11);  // the knee's turn
  answer_all(t, 11);
  t.on_joint_sensor(sensor(Joint::kHip, 10, 999));   // the same sample again
  t.on_joint_sensor(sensor(Joint::kKnee, 10, 777));  // sampled at the previous command
  EXPECT_FALSE(t.all_answered());
  t.close_read(2000, fb);
  EXPECT_FALSE(fb.joints[0].joint_sensor_fresh);
  EXPECT_EQ(fb.joints[0].joint_sensor_raw, 1234) << "the last accepted reading stays";
  EXPECT_EQ(fb.joints[0].joint_sensor_time_ns, 1000) << "with its own time";
  EXPECT_FALSE(fb.joints[1].joint_sensor_fresh);
  EXPECT_EQ(fb.joints[1].joint_sensor_raw, 0);
  EXPECT_TRUE(fb.joints[1].fresh) << "a missing joint sensor does not make the feedback stale";
  // The knee's answer to 11 arriving after 12 went out is stale too.
  t.command_sent(12);
  t.on_joint_sensor(sensor(Joint::kKnee, 11, 555, false));
  answer_all(t, 12);
  t.on_joint_sensor(sensor(Joint::kAnkle, 12, 4321, false));
  EXPECT_TRUE(t.all_answered());
  t.close_read(3000, fb);
  EXPECT_FALSE(fb.joints[1].joint_sensor_fresh);
  EXPECT_TRUE(fb.joints[2].joint_sensor_fresh);
  EXPECT_FALSE(fb.joints[2].joint_sensor_ok);
  EXPECT_EQ(fb.joints[2].joint_sensor_raw, 4321);
  EXPECT_EQ(fb.joints[2].joint_sensor_time_ns, 3000);
  EXPECT_EQ(t.stats().joint_sensor_fresh, 2u);
  EXPECT_EQ(t.stats().joint_sensor_duplicate, 1u);
  EXPECT_EQ(t.stats().joint_sensor_stale, 2u);
  EXPECT_EQ(t.stats().timeouts, 0u);
}

TEST(FeedbackTracker, WithoutAScheduleNoJointSensorIsAwaited) {
  FeedbackTracker t(3);
  t.command_sent(0);
  answer_all(t, 0);
  EXPECT_TRUE(t.all_answered());
}

TEST(FeedbackTracker, EstopIsTheStoBitOfAnyDrive) {
  FeedbackTracker t(3);
  hal::Feedback fb;
  t.command_sent(1);
  answer_all(t, 1);
  t.close_read(0, fb);
  EXPECT_FALSE(fb.estop_pressed);
  for (Joint pressed : {Joint::kHip, Joint::kKnee, Joint::kAnkle}) {
    for (const std::uint8_t k : {std::uint8_t{2}, std::uint8_t{3}}) {
      t.command_sent(k);
      for (Joint j : {Joint::kHip, Joint::kKnee, Joint::kAnkle}) {
        FeedbackMessage m = answer(j, k);
        // k = 2: STO open on one drive (motor power gone, not ready); k = 3: closed again.
        if (j == pressed && k == 2) m.status = hal::status::kSafeTorqueOff;
        t.on_feedback(m, 0);
      }
      t.close_read(k, fb);
      EXPECT_EQ(fb.estop_pressed, k == 2) << hal::kJointNames[static_cast<std::size_t>(pressed)] << " k " << int(k);
      EXPECT_EQ((fb.joints[static_cast<std::size_t>(pressed)].status & hal::status::kSafeTorqueOff) != 0, k == 2);
    }
  }
  // A drive that goes silent after reporting STO keeps the e-stop pressed.
  t.command_sent(4);
  FeedbackMessage m = answer(Joint::kKnee, 4);
  m.status = hal::status::kSafeTorqueOff;
  t.on_feedback(m, 0);
  t.close_read(4, fb);
  for (std::uint8_t k = 5; k < 9; ++k) {
    t.command_sent(k);
    t.close_read(k, fb);
    EXPECT_TRUE(fb.estop_pressed) << int(k);
  }
  EXPECT_TRUE(t.lost(1));
}

// --- the drive emulator's core ---

tools::EmulatorConfig bench_config() {
  return tools::emulator_config_from_board(LLRR_SOURCE_DIR "/boards/vcan-bench/board.yaml");
}

struct Bus {
  explicit Bus(const tools::EmulatorConfig& c) : protocol(c.can), drives(c) {}
  hal::DriveProtocol protocol;
  tools::EmulatedDrives drives;
  std::vector<hal::CanFrame> out;

  void nmt(hal::NmtCommand c, hal::TimeNs now) {
    hal::CanFrame f;
    ASSERT_EQ(protocol.encode_nmt({c, 0}, f), hal::EncodeResult::kOk);
    drives.on_frame(f, now, out);
  }
  void command(const hal::Command& c, std::uint8_t seq, hal::TimeNs now) {
    hal::CanFrame f;
    ASSERT_EQ(protocol.encode_command(c, seq, f), hal::EncodeResult::kOk);
    drives.on_frame(f, now, out);
  }
  // Boot-up, then NMT start: the drives answer commands from now on.
  void start_operational() {
    drives.boot(0, out);
    nmt(hal::NmtCommand::kStart, 0);
    take();
  }
  std::vector<hal::DecodedFrame> take() {
    std::vector<hal::DecodedFrame> r;
    for (const auto& f : out) {
      hal::DecodedFrame d;
      EXPECT_EQ(protocol.decode(f, d), hal::DecodeResult::kOk) << "emulator sent an undecodable frame";
      r.push_back(d);
    }
    out.clear();
    return r;
  }
};

// The in-process plant backend driven as the emulator drives its plant: cycle k is a write
// at k periods and a read one period later.
struct ReferencePlant {
  explicit ReferencePlant(const tools::EmulatorConfig& cfg)
      : hw(cfg.plant), period(static_cast<hal::TimeNs>(1e9 / cfg.rate_hz)) {
    hw.start();
    hw.read(0, fb);
  }
  void cycle(int k, const hal::Command& cmd) {
    hw.write(k * period, (k + 1) * period, cmd);
    hw.read((k + 1) * period, fb);
  }
  hal::PlantHardware hw;
  hal::TimeNs period;
  hal::Feedback fb;
};

int count(const std::vector<hal::DecodedFrame>& v, hal::FrameKind k) {
  int n = 0;
  for (const auto& d : v) n += d.type.kind == k ? 1 : 0;
  return n;
}

TEST(EmulatedDrives, BootsToPreOperationalAndAnswersOnlyWhenOperational) {
  Bus bus(bench_config());
  bus.drives.boot(0, bus.out);
  auto f = bus.take();
  ASSERT_EQ(count(f, hal::FrameKind::kHeartbeat), 6);  // boot-up + PRE-OPERATIONAL, each drive
  EXPECT_EQ(f[0].heartbeat.state, hal::NmtState::kBootUp);
  EXPECT_EQ(f.back().heartbeat.state, hal::NmtState::kPreOperational);
  bus.command(hal::Command{}, 1, 1000);
  EXPECT_TRUE(bus.take().empty()) << "PRE-OPERATIONAL drives do not process PDOs";
  EXPECT_EQ(bus.drives.stats().cycles, 0u);
  bus.nmt(hal::NmtCommand::kStart, 2000);
  f = bus.take();
  ASSERT_EQ(count(f, hal::FrameKind::kHeartbeat), 3);
  EXPECT_EQ(f[0].heartbeat.state, hal::NmtState::kOperational);
  bus.command(hal::Command{}, 42, 3000);
  f = bus.take();
  ASSERT_EQ(count(f, hal::FrameKind::kFeedback), 3);
  ASSERT_EQ(count(f, hal::FrameKind::kJointSensor), 1) << "42 % 5 = 2: the ankle's joint sensor";
  for (const auto& d : f) {
    EXPECT_EQ(d.type.kind == hal::FrameKind::kFeedback ? d.feedback.sequence : d.joint_sensor.sequence, 42);
  }
  EXPECT_EQ(bus.drives.stats().cycles, 1u);
}

// NMT reset communication: boot-up, then PRE-OPERATIONAL, the bridge released, the command
// watchdog's latched timeout cleared; a hardware fault the drive booted with stays latched.
TEST(EmulatedDrives, ResetCommunicationClearsTheWatchdogTimeoutOnly) {
  tools::EmulatorConfig cfg = bench_config();
  cfg.command_timeout_ns = 5'000'000;
  cfg.faults.boot_faults.push_back(tools::parse_boot_fault("ankle:encoder"));
  Bus bus(cfg);
  bus.start_operational();
  hal::Command cmd;
  for (auto& j : cmd.joints) j.enable = true;
  bus.command(cmd, 1, 1'000'000);
  bus.take();
  bus.drives.tick(1'000'000 + 5'000'001, bus.out);  // the controller is gone: the watchdog trips
  bus.take();
  EXPECT_EQ(bus.drives.faults(0), hal::drive_fault::kCommandTimeout);
  EXPECT_EQ(bus.drives.faults(2), hal::drive_fault::kEncoder | hal::drive_fault::kCommandTimeout);
  bus.nmt(hal::NmtCommand::kResetCommunication, 7'000'000);
  const auto f = bus.take();
  ASSERT_EQ(count(f, hal::FrameKind::kHeartbeat), 6);
  for (std::size_t i = 0; i < f.size(); ++i) {
    EXPECT_EQ(f[i].heartbeat.state, i % 2 == 0 ? hal::NmtState::kBootUp : hal::NmtState::kPreOperational)
        << "boot-up first, then PRE-OPERATIONAL, drive by drive";
  }
  EXPECT_EQ(bus.drives.stats().resets, 3u);
  EXPECT_EQ(bus.drives.faults(0), 0);
  EXPECT_EQ(bus.drives.faults(1), 0);
  EXPECT_EQ(bus.drives.faults(2), hal::drive_fault::kEncoder) << "a hardware fault survives the reset";
  // Started again, the next disabled command is answered fault-free but for the ankle, and
  // nothing is enabled.
  bus.nmt(hal::NmtCommand::kStart, 8'000'000);
  bus.take();
  bus.command(hal::Command{}, 2, 8'000'000);
  int answers = 0;
  for (const auto& d : bus.take()) {
    if (d.type.kind != hal::FrameKind::kFeedback) continue;
    ++answers;
    EXPECT_EQ(d.feedback.faults, d.feedback.joint == Joint::kAnkle ? hal::drive_fault::kEncoder : 0);
    EXPECT_EQ(d.feedback.status & hal::status::kEnabled, 0);
  }
  EXPECT_EQ(answers, 3);
}

TEST(FaultPlan, ErrorPassiveBurstSpec) {
  tools::FaultPlan p;
  tools::parse_error_passive("0.5", p);
  EXPECT_DOUBLE_EQ(*p.error_passive_s, 0.5);
  EXPECT_EQ(p.error_passive_frames, 10);
  tools::parse_error_passive("1:25", p);
  EXPECT_EQ(p.error_passive_frames, 25);
  EXPECT_THROW(tools::parse_error_passive("1:0", p), std::invalid_argument);
  EXPECT_THROW(tools::parse_error_passive("1:2.5", p), std::invalid_argument);
  EXPECT_THROW(tools::parse_error_passive("x", p), std::invalid_argument);
}

TEST(FaultPlan, BootFaultNamesTheHardwareFault) {
  EXPECT_EQ(tools::parse_boot_fault("knee").bits, hal::drive_fault::kInternal);
  EXPECT_EQ(tools::parse_boot_fault("hip:overcurrent").bits, hal::drive_fault::kOvercurrent);
  EXPECT_EQ(tools::parse_boot_fault("ankle:overtemperature").joint, 2);
  EXPECT_THROW(tools::parse_boot_fault("knee:command_timeout"), std::invalid_argument)
      << "the watchdog's timeout is not a fault a drive boots with";
  EXPECT_THROW(tools::parse_boot_fault("knee:melted"), std::invalid_argument);
  EXPECT_THROW(tools::parse_boot_fault("elbow"), std::invalid_argument);
}

// Lockstep: N commands over the bus move the plant exactly as N cycles of the in-process
// plant backend (read at t_k, then write), whatever the wall-clock times of the frames.
TEST(EmulatedDrives, LockstepMatchesThePlantBackendCycleForCycle) {
  const tools::EmulatorConfig cfg = bench_config();
  Bus bus(cfg);
  bus.start_operational();
  ReferencePlant ref(cfg);
  const hal::Feedback& rfb = ref.fb;
  hal::Command cmd;
  for (auto& j : cmd.joints) {
    j.enable = true;
    j.duty = 0.3f;
  }
  // The reference gets what the drives get: the duty as quantised on the wire.
  hal::CanFrame wire;
  ASSERT_EQ(bus.protocol.encode_command(cmd, 0, wire), hal::EncodeResult::kOk);
  hal::CommandMessage received;
  ASSERT_EQ(bus.protocol.decode_command(wire, received), hal::DecodeResult::kOk);
  for (int k = 0; k < 200; ++k) {
    ref.cycle(k, received.command);
    // Wall times deliberately irregular: they must not matter.
    bus.command(cmd, static_cast<std::uint8_t>(k), 1000 + 7919 * k * (k % 3));
    const auto f = bus.take();
    ASSERT_EQ(count(f, hal::FrameKind::kFeedback), 3);
    for (const auto& d : f) {
      if (d.type.kind != hal::FrameKind::kFeedback) continue;
      const auto j = static_cast<std::size_t>(d.feedback.joint);
      EXPECT_EQ(d.feedback.encoder_counts, hal::sign_extend_24(static_cast<std::uint32_t>(rfb.joints[j].encoder_counts)))
          << "cycle " << k << " joint " << j;
      EXPECT_EQ(d.feedback.status, rfb.joints[j].status);
    }
  }
  EXPECT_NE(rfb.joints[1].encoder_counts, 0) << "the plant should have moved under 30% duty";
}

TEST(EmulatedDrives, CommandTimeoutOpensEnabledBridgesWithEmcy) {
  tools::EmulatorConfig cfg = bench_config();
  cfg.command_timeout_ns = 5'000'000;
  Bus bus(cfg);
  bus.start_operational();
  hal::Command cmd;
  cmd.joints[1].enable = true;  // only the knee
  bus.command(cmd, 1, 1'000'000);
  bus.take();
  bus.drives.tick(1'000'000 + 5'000'000, bus.out);  // exactly the timeout: not yet
  EXPECT_EQ(count(bus.take(), hal::FrameKind::kEmcy), 0);
  bus.drives.tick(1'000'000 + 5'000'001, bus.out);
  const auto f = bus.take();
  ASSERT_EQ(count(f, hal::FrameKind::kEmcy), 1);
  for (const auto& d : f) {
    if (d.type.kind != hal::FrameKind::kEmcy) continue;
    EXPECT_EQ(d.emcy.joint, Joint::kKnee);
    EXPECT_EQ(d.emcy.error_code, hal::emcy_code::kRpdoTimeout);
    EXPECT_EQ(d.emcy.faults, hal::drive_fault::kCommandTimeout);
  }
  EXPECT_EQ(bus.drives.faults(0), 0) << "a disabled drive has nothing to protect";
  bus.command(cmd, 2, 7'000'000);
  for (const auto& d : bus.take()) {
    if (d.type.kind == hal::FrameKind::kFeedback && d.feedback.joint == Joint::kKnee) {
      EXPECT_EQ(d.feedback.faults, hal::drive_fault::kCommandTimeout);
      EXPECT_EQ(d.feedback.status & hal::status::kEnabled, 0);
    }
  }
}

TEST(EmulatedDrives, FaultPlanActsAtItsEmulatedTime) {
  tools::EmulatorConfig cfg = bench_config();
  cfg.command_timeout_ns = 0;
  cfg.faults.silence.push_back(tools::parse_joint_at("ankle@0.005", false, false));
  cfg.faults.drive_faults.push_back(tools::parse_joint_at("hip@0.003", true, false));
  Bus bus(cfg);
  bus.start_operational();
  for (int k = 0; k < 8; ++k) {
    bus.command(hal::Command{}, static_cast<std::uint8_t>(k), 0);
    const auto f = bus.take();
    bool ankle = false;
    std::uint16_t hip_faults = 0;
    for (const auto& d : f) {
      if (d.type.kind != hal::FrameKind::kFeedback) continue;
      ankle = ankle || d.feedback.joint == Joint::kAnkle;
      if (d.feedback.joint == Joint::kHip) hip_faults = d.feedback.faults;
    }
    // Cycle k+1 answers command k and covers emulated time [k, k+1) ms.
    EXPECT_EQ(ankle, k < 5) << "cycle " << k + 1;
    EXPECT_EQ(hip_faults != 0, k >= 3) << "cycle " << k + 1;
    if (k == 3) {
      EXPECT_EQ(count(f, hal::FrameKind::kEmcy), 1) << "the fault is announced once";
    }
  }
  // Recorded as the cycle whose answer first shows them (what the bench's detection times
  // are counted from): the hip fault at cycle 4, the ankle's silence at cycle 6.
  const auto& inj = bus.drives.injections();
  ASSERT_EQ(inj.size(), 2u);
  EXPECT_EQ(inj[0].joint, 0);
  EXPECT_EQ(inj[0].cycle, 4u);
  EXPECT_DOUBLE_EQ(inj[0].t_s, 0.003);
  EXPECT_EQ(inj[1].joint, 2);
  EXPECT_EQ(inj[1].cycle, 6u);
  EXPECT_DOUBLE_EQ(inj[1].t_s, 0.005);
}

// After answering the command with sequence s, joint s % 5 (if any) sends its joint-sensor
// frame carrying s, right after its own feedback, with the plant's joint-sensor reading.
TEST(EmulatedDrives, JointSensorFramesFollowTheSequenceSchedule) {
  const tools::EmulatorConfig cfg = bench_config();
  ASSERT_EQ(cfg.can.joint_sensor_period_cycles, 5);
  Bus bus(cfg);
  bus.start_operational();
  ReferencePlant ref(cfg);
  const hal::Feedback& rfb = ref.fb;
  std::array<int, 3> per_joint{};
  int frames = 0;
  // 300 commands: more than one wrap of the sequence, which starts near it.
  for (int k = 0; k < 300; ++k) {
    const auto seq = static_cast<std::uint8_t>(240 + k);
    ref.cycle(k, hal::Command{});
    bus.command(hal::Command{}, seq, 0);
    const auto f = bus.take();
    const int due = seq % 5 < 3 ? seq % 5 : -1;
    ASSERT_EQ(count(f, hal::FrameKind::kJointSensor), due >= 0 ? 1 : 0) << "sequence " << int(seq);
    ASSERT_EQ(count(f, hal::FrameKind::kFeedback), 3);
    for (std::size_t i = 0; i < f.size(); ++i) {
      if (f[i].type.kind != hal::FrameKind::kJointSensor) continue;
      const hal::JointSensorMessage& js = f[i].joint_sensor;
      const auto j = static_cast<std::size_t>(js.joint);
      EXPECT_EQ(static_cast<int>(j), due);
      EXPECT_EQ(js.sequence, seq);
      ASSERT_GT(i, 0u);
      EXPECT_EQ(f[i - 1].type.kind, hal::FrameKind::kFeedback) << "right after a feedback";
      EXPECT_EQ(f[i - 1].feedback.joint, js.joint) << "its own";
      EXPECT_EQ(js.raw, rfb.joints[j].joint_sensor_raw) << "cycle " << k;
      EXPECT_EQ(js.ok, rfb.joints[j].joint_sensor_ok) << "cycle " << k;
      ++per_joint[j];
      ++frames;
    }
  }
  // Sequences 240..255, 0..255, 0..27: hand-counted per joint.
  EXPECT_EQ(per_joint, (std::array<int, 3>{4 + 52 + 6, 3 + 51 + 6, 3 + 51 + 6}));
  EXPECT_EQ(bus.drives.stats().joint_sensor_sent, static_cast<std::uint64_t>(frames));
}

TEST(EmulatedDrives, SilencedDrivesSendNoJointSensorAndDropsSpareIt) {
  tools::EmulatorConfig cfg = bench_config();
  cfg.faults.silence.push_back(tools::parse_joint_at("knee", false, false));
  tools::parse_drop("100", cfg.faults);
  Bus bus(cfg);
  bus.start_operational();
  for (int k = 0; k < 10; ++k) {
    bus.command(hal::Command{}, static_cast<std::uint8_t>(k), 0);
    const auto f = bus.take();
    EXPECT_EQ(count(f, hal::FrameKind::kFeedback), 0) << "every feedback dropped";
    EXPECT_EQ(count(f, hal::FrameKind::kJointSensor), k % 5 == 0 || k % 5 == 2 ? 1 : 0) << k;
  }
}

// --estop T presses the plant's e-stop hook at emulated time T and opens the drives' STO
// inputs: the answers of that cycle are the first to show it (STO open, and not ready as the
// in-process plant backend reports).
TEST(EmulatedDrives, EstopOfTheFaultPlanPressesThePlantEstop) {
  tools::EmulatorConfig cfg = bench_config();
  cfg.command_timeout_ns = 0;
  cfg.faults.estop_s = 0.004;
  Bus bus(cfg);
  bus.start_operational();
  ReferencePlant ref(cfg);
  ref.hw.set_estop(true);
  ref.cycle(0, hal::Command{});
  const hal::Feedback& rfb = ref.fb;
  for (int k = 0; k < 8; ++k) {
    bus.command(hal::Command{}, static_cast<std::uint8_t>(k), 0);
    for (const auto& d : bus.take()) {
      if (d.type.kind != hal::FrameKind::kFeedback) continue;
      const auto j = static_cast<std::size_t>(d.feedback.joint);
      if (k < 4) {
        EXPECT_NE(d.feedback.status & hal::status::kReady, 0) << "cycle " << k + 1;
        EXPECT_EQ(d.feedback.status & hal::status::kSafeTorqueOff, 0) << "cycle " << k + 1;
      } else {
        EXPECT_EQ(d.feedback.status, rfb.joints[j].status | hal::status::kSafeTorqueOff)
            << "the plant's e-stopped status and the open STO input, cycle " << k + 1;
        EXPECT_EQ(d.feedback.status & hal::status::kReady, 0) << "cycle " << k + 1;
      }
    }
  }
  const auto& inj = bus.drives.injections();
  ASSERT_EQ(inj.size(), 1u);
  EXPECT_EQ(inj[0].what, "estop");
  EXPECT_EQ(inj[0].cycle, 5u);
  EXPECT_DOUBLE_EQ(inj[0].t_s, 0.004);
}

// --- the plant the emulator serves: the board's world, or --world and --start-q-deg ---

namespace fs = std::filesystem;
constexpr double kRadPerDeg = std::numbers::pi / 180.0;
const std::string kBenchBoard = LLRR_SOURCE_DIR "/boards/vcan-bench/board.yaml";

// A joint sensor as the shipped worlds mount it (reading 0 at model angle 0, counting with q,
// 14 bits): the reading of angle q, from the angle alone.
int sensor_raw(double q_rad) {
  const long n = std::lround(q_rad * 16384.0 / (2.0 * std::numbers::pi));
  return static_cast<int>(((n % 16384) + 16384) % 16384);
}
// Counts between two 14-bit readings, the short way round the circle.
int sensor_distance(int a, int b) {
  const int d = std::abs(a - b) % 16384;
  return std::min(d, 16384 - d);
}

// The first answer of each drive (and the joint sensors of sequences 0, 1, 2: hip, knee,
// ankle), drives disabled, against what the world says the drives power up with: counter at
// encoders.start_counts, sensors reading the start pose. The limb hardly moves in these 3 ms
// (braked bridges, the leg near its rest): one count of either is the allowance.
void expect_power_up_answers(const tools::EmulatorConfig& cfg, const std::array<double, 3>& q0_deg,
                             const std::array<std::int32_t, 3>& start_counts) {
  Bus bus(cfg);
  const auto& q = bus.drives.plant().plant().state().q_rad;
  for (std::size_t j = 0; j < 3; ++j) {
    EXPECT_NEAR(q[static_cast<Eigen::Index>(j)], q0_deg[j] * kRadPerDeg, 1e-12) << "the plant starts at the pose, joint " << j;
  }
  bus.start_operational();
  std::array<bool, 3> counts_seen{}, sensor_seen{};
  for (std::uint8_t seq = 0; seq < 3; ++seq) {
    bus.command(hal::Command{}, seq, 0);
    for (const auto& d : bus.take()) {
      if (seq == 0 && d.type.kind == hal::FrameKind::kFeedback) {
        const auto j = static_cast<std::size_t>(d.feedback.joint);
        // The wire carries the counter's low 24 bits, sign-extended (PROTOCOL.md).
        const std::int32_t expected = hal::sign_extend_24(static_cast<std::uint32_t>(start_counts[j]) & 0xFFFFFFu);
        EXPECT_LE(std::abs(d.feedback.encoder_counts - expected), 1) << "joint " << j << ": " << d.feedback.encoder_counts;
        counts_seen[j] = true;
      }
      if (d.type.kind == hal::FrameKind::kJointSensor) {
        const auto j = static_cast<std::size_t>(d.joint_sensor.joint);
        EXPECT_EQ(j, seq);
        EXPECT_TRUE(d.joint_sensor.ok);
        EXPECT_LE(sensor_distance(d.joint_sensor.raw, sensor_raw(q0_deg[j] * kRadPerDeg)), 1)
            << "joint " << j << ": " << d.joint_sensor.raw << " for " << q0_deg[j] << " deg";
        sensor_seen[j] = true;
      }
    }
  }
  EXPECT_EQ(counts_seen, (std::array<bool, 3>{true, true, true}));
  EXPECT_EQ(sensor_seen, (std::array<bool, 3>{true, true, true}));
}

TEST(EmulatorPlant, TheBenchBoardServesTheNominalWorld) {
  const tools::EmulatorConfig cfg = bench_config();
  ASSERT_NE(cfg.plant.world, nullptr) << "boards/vcan-bench/board.yaml names backend.plant.world";
  EXPECT_EQ(fs::path(cfg.plant.world->path), (fs::path(LLRR_SOURCE_DIR) / "boards/sim/worlds/nominal.yaml").lexically_normal());
  EXPECT_TRUE(cfg.plant.world->patient.present) << "the reference patient's leg is in the world";
  EXPECT_TRUE(tools::board_plant_mismatches(kBenchBoard, cfg).empty());
  // The nominal world: standing neutral, counters at 0.
  expect_power_up_answers(cfg, {-90.0, 0.0, 90.0}, {0, 0, 0});
}

TEST(EmulatorPlant, WorldAndStartPoseOverridesActAsTheFirmwares) {
  // --world resolves against the current directory, not the board's folder.
  const fs::path world = fs::path(LLRR_SOURCE_DIR) / "boards/sim/worlds/heavy-leg.yaml";
  tools::PlantOverrides o;
  o.world = fs::relative(world, fs::current_path()).string();
  ASSERT_TRUE(fs::path(o.world).is_relative()) << o.world;
  ASSERT_FALSE(fs::exists(fs::path(kBenchBoard).parent_path() / o.world)) << "the board's folder would not find it";
  o.start_q_deg = std::array<double, 3>{-83.0, -35.0, 97.0};
  const tools::EmulatorConfig cfg = tools::emulator_config_from_board(kBenchBoard, o);
  ASSERT_NE(cfg.plant.world, nullptr);
  EXPECT_TRUE(fs::equivalent(cfg.plant.world->path, world));
  EXPECT_EQ(cfg.plant.world->description, sim::load_world(world.string()).description);
  EXPECT_GT(cfg.plant.world->patient.leg_mass_scale, 1.0) << "the heavy leg, not the board's nominal one";
  expect_power_up_answers(cfg, *o.start_q_deg, {0, 0, 0});
  // A world that does not load is the world's error, naming the file.
  tools::PlantOverrides bad;
  bad.world = "/nonexistent/world.yaml";
  try {
    (void)tools::emulator_config_from_board(kBenchBoard, bad);
    ADD_FAILURE() << "a missing world loaded";
  } catch (const firmware::BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("world file '/nonexistent/world.yaml' refused"), std::string::npos) << e.what();
  }
}

// A world's power-up counts anywhere in the drive's 32-bit counter: beyond the wire's 24 bits
// (the hip), just below the 24-bit wrap (the knee), small (the ankle).
TEST(EmulatorPlant, TheWorldsEncoderStartCountsAreTheDrivesPowerUpCounts) {
  const std::array<std::int32_t, 3> counts{-1234567890, 8388000, 123457};
  tools::PlantOverrides o;
  o.world = firmware::world_test::derived_world(
      "nominal", "emu_counts",
      {{"encoders:", "encoders: {start_counts: [-1234567890, 8388000, 123457]}"}, {"start_q_deg:", "start_q_deg: [-83, -35, 97]"}});
  const tools::EmulatorConfig cfg = tools::emulator_config_from_board(kBenchBoard, o);
  ASSERT_NE(cfg.plant.world, nullptr);
  EXPECT_EQ(cfg.plant.world->encoder_start_counts, counts);
  expect_power_up_answers(cfg, {-83.0, -35.0, 97.0}, counts);
}

// The board must describe what the emulated drives do, or the firmware misreads them.
TEST(EmulatorPlant, BoardAndPlantMismatchesAreNamed) {
  std::ifstream in(kBenchBoard);
  std::ostringstream text;
  text << in.rdbuf();
  std::string board = text.str();
  const std::string dir = fs::path(kBenchBoard).parent_path().string() + "/";
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"robot: robot.yaml", "robot: " + dir + "robot.yaml"},
           {"can: can.yaml", "can: " + dir + "can.yaml"},
           {"world: ../sim/worlds/nominal.yaml", "world: " + dir + "../sim/worlds/nominal.yaml"},
           {"  absolute: false", "  absolute: true"}}) {
    const auto at = board.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    board.replace(at, from.size(), to);
  }
  const std::string path = (fs::path(::testing::TempDir()) / "llrr_emu_absolute_board.yaml").string();
  firmware::world_test::write_atomically(path, board);
  const tools::EmulatorConfig cfg = tools::emulator_config_from_board(path);
  const auto m = tools::board_plant_mismatches(path, cfg);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NE(m[0].find("encoders.absolute: true"), std::string::npos) << m[0];
  EXPECT_NE(m[0].find("nominal.yaml"), std::string::npos) << m[0];
  // And the other way round: joint sensors on the board, no world behind the drives.
  tools::EmulatorConfig robot_alone = bench_config();
  robot_alone.plant.world = nullptr;
  const auto n = tools::board_plant_mismatches(kBenchBoard, robot_alone);
  ASSERT_EQ(n.size(), 1u);
  EXPECT_NE(n[0].find("joint_sensors"), std::string::npos) << n[0];
  // A world whose knee sensor the board reads at another resolution, or the wire cannot carry.
  for (const int bits : {12, 16}) {
    tools::EmulatorConfig other = bench_config();
    auto w = std::make_shared<sim::World>(*other.plant.world);
    w->joint_sensors[1].bits = bits;
    other.plant.world = w;
    const auto b = tools::board_plant_mismatches(kBenchBoard, other);
    ASSERT_EQ(b.size(), bits > 14 ? 2u : 1u) << bits;
    EXPECT_NE(b.back().find("joint_sensors.bits[1] = 14"), std::string::npos) << b.back();
    EXPECT_NE(b.back().find("knee joint sensor has " + std::to_string(bits)), std::string::npos) << b.back();
    if (bits > 14) {
      EXPECT_NE(b.front().find("the JOINT_SENSOR frame carries 14"), std::string::npos) << b.front();
    }
  }
}

// A robot without joint sensors (homed against its end stops) behind the bus: its board has
// no joint_sensors section and its world mounts none, which agree; the same board in front of
// a world that mounts sensors is named.
TEST(EmulatorPlant, ABoardWithoutJointSensorsAgreesWithAWorldThatMountsNone) {
  const std::string board = bench::homing_bench_board(::testing::TempDir() + "llrr_emu_homing_board");
  const tools::EmulatorConfig none = tools::emulator_config_from_board(board);
  ASSERT_NE(none.plant.world, nullptr);
  for (const auto& s : none.plant.world->joint_sensors) ASSERT_FALSE(s.present);
  const auto agree = tools::board_plant_mismatches(board, none);
  EXPECT_TRUE(agree.empty()) << agree.front();
  tools::EmulatorConfig mounted = none;
  auto w = std::make_shared<sim::World>(*none.plant.world);
  w->joint_sensors[2].present = true;
  w->joint_sensors[2].bits = 14;
  mounted.plant.world = w;
  const auto m = tools::board_plant_mismatches(board, mounted);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_NE(m[0].find("has no joint_sensors section"), std::string::npos) << m[0];
  EXPECT_NE(m[0].find("mounts joint sensors"), std::string::npos) << m[0];
}

TEST(FaultPlan, RejectsMalformedSpecs) {
  EXPECT_THROW(tools::parse_joint_at("elbow@1", true, false), std::invalid_argument);
  EXPECT_THROW(tools::parse_joint_at("knee", true, false), std::invalid_argument);
  EXPECT_THROW(tools::parse_joint_at("knee@x", true, false), std::invalid_argument);
  EXPECT_THROW(tools::parse_joint_at("knee@1:5", true, false), std::invalid_argument);
  EXPECT_EQ(tools::parse_joint_at("knee@1.5:-300", true, true).counts, -300);
  tools::FaultPlan p;
  EXPECT_THROW(tools::parse_drop("120", p), std::invalid_argument);
  tools::parse_drop("25@0.5", p);
  EXPECT_DOUBLE_EQ(p.drop_feedback_pct, 25.0);
  EXPECT_DOUBLE_EQ(p.drop_from_s, 0.5);
}

}  // namespace
}  // namespace llrr
