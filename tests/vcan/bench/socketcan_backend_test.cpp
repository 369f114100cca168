// The SocketCAN backend against the drive emulator (and hand-made frames) on vcan: the
// start-up handshake, what read() makes of stale, duplicate, malformed and error frames,
// and the clean shutdown.
#include <gtest/gtest.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "hal/socketcan/frame_convert.h"
#include "hal/socketcan/socketcan_hardware.h"
#include "tests/vcan/bench/bench_support.h"

namespace llrr {
namespace {

hal::SocketcanConfig backend_config() { return bench::bench_backend_config(); }

bool all_enabled(const hal::Feedback& fb) {
  for (const auto& j : fb.joints) {
    if (!j.fresh || (j.status & hal::status::kEnabled) == 0) return false;
  }
  return true;
}

// Enables all three drives (write + read) until they report it, bounded.
void enable_all(hal::SocketcanHardware& hw, hal::Feedback& fb, hal::Command& cmd, hal::TimeNs& t) {
  for (auto& j : cmd.joints) j.enable = true;
  for (int k = 0; k < 200 && !all_enabled(fb); ++k) {
    ASSERT_EQ(hw.write(t, t + 1'000'000, cmd), hal::IoStatus::kOk);
    t += 1'000'000;
    (void)hw.read(t, fb);
  }
  ASSERT_TRUE(all_enabled(fb)) << "the drives never reported enabled";
}

TEST(SocketcanBackend, StartsWhenAllThreeDrivesAreHealthyAndStopsThemCleanly) {
  bench::EmulatorThread emu(bench::bench_emulator_config());
  // Every read here expects its answers: wait for them as long as a slow machine needs (an
  // instrumented build under emulation in a loaded VM took more than 20 ms once). A read
  // returns as soon as the answers are in, so this costs nothing where they are prompt.
  hal::SocketcanConfig config = backend_config();
  config.feedback_wait_ns = 1'000'000'000;
  hal::SocketcanHardware hw(config);
  ASSERT_TRUE(hw.start()) << hw.error();
  hal::Feedback fb;
  EXPECT_EQ(hw.read(0, fb), hal::IoStatus::kOk);
  hal::Feedback fb2;
  const hal::TimeNs t0 = bench::realtime_now_ns();
  EXPECT_EQ(hw.read(1'000'000, fb2), hal::IoStatus::kOk) << "a read without a write polls the drives";
  const hal::TimeNs read_wall_ns = bench::realtime_now_ns() - t0;
  for (const auto& j : fb2.joints) {
    EXPECT_TRUE(j.fresh);
    // The poll went out inside this read, so each answer arrived during it: its time is the
    // read's `now` minus its age, which is less than the read's own duration.
    EXPECT_LT(j.sample_time_ns, 1'000'000) << "a fresh sample carries its frame's arrival time";
    EXPECT_GE(j.sample_time_ns, 1'000'000 - read_wall_ns);
  }
  EXPECT_EQ(hw.stats().polls, 1u);
  for (const auto& j : fb.joints) {
    EXPECT_TRUE(j.fresh);
    EXPECT_NE(j.status & hal::status::kReady, 0);
    EXPECT_EQ(j.status & hal::status::kEnabled, 0);
  }
  hal::Command cmd;
  for (auto& j : cmd.joints) j.enable = true;
  // Cycles until every drive reports enabled (the plant's enable delay is 2 ms of lockstep
  // time, i.e. a few answered commands; an answer late under emulation costs one more).
  int k = 1;
  for (; k <= 200 && !all_enabled(fb); ++k) {
    ASSERT_EQ(hw.write(k * 1'000'000, (k + 1) * 1'000'000, cmd), hal::IoStatus::kOk);
    (void)hw.read((k + 1) * 1'000'000, fb);
  }
  for (const auto& j : fb.joints) EXPECT_NE(j.status & hal::status::kEnabled, 0) << "enabled within 200 commands";
  // As at the end of a session: a last write with no read after it. stop() takes its answers
  // before sending its own commands, so none of them arrives stale.
  ASSERT_EQ(hw.write(k * 1'000'000, (k + 1) * 1'000'000, cmd), hal::IoStatus::kOk);
  hw.stop();
  EXPECT_EQ(hw.tracker_stats().stale, 0u) << "every answer matched the command outstanding when it came";
  EXPECT_EQ(hw.tracker_stats().duplicate, 0u);
  emu.stop();
  const auto& cmds = emu.drives().commands();
  ASSERT_GE(cmds.size(), 3u);
  // Shutdown: zero duty with the enables as they were, then disabled, then NMT stop.
  EXPECT_EQ(cmds.back().enable_mask, 0);
  EXPECT_EQ(cmds.back().max_abs_duty, 0.0f);
  for (std::size_t j = 0; j < hal::kJointCount; ++j) EXPECT_EQ(emu.drives().nmt_state(j), hal::NmtState::kStopped);
  EXPECT_EQ(hw.stats().tx_failures, 0u);
  EXPECT_EQ(hw.stats().malformed, 0u);
  // The start-up read every drive's identity by SDO (llrr-drive-emu's placeholders).
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    const hal::DriveIdentity& id = hw.identity()[j];
    EXPECT_TRUE(id.read);
    EXPECT_EQ(id.node_id, j + 1);
    EXPECT_EQ(id.vendor_id, tools::EmulatedDrives::kVendorId);
    EXPECT_EQ(id.product_code, tools::EmulatedDrives::kProductCode);
    EXPECT_EQ(id.revision, tools::EmulatedDrives::kRevision);
    EXPECT_EQ(id.serial, tools::EmulatedDrives::kSerialBase + j + 1);
  }
  EXPECT_EQ(emu.drives().stats().sdo_requests, 12u);
  // The start-up reset every drive's communication once, and stop() confirmed them disabled.
  EXPECT_EQ(emu.drives().stats().resets, 3u);
  EXPECT_TRUE(hw.shutdown().ran);
  EXPECT_EQ(hw.shutdown().disable_commands, 1) << "the first disabled command is confirmed by all three";
  EXPECT_EQ(hw.shutdown().unconfirmed_mask, 0);
  EXPECT_TRUE(hw.shutdown().nmt_stop_sent);
}

// A read with no command outstanding after an enabling command sends nothing: the drives'
// command watchdog sees no new command and trips (it would never trip if the read re-sent the
// last command with a fresh sequence, as the backend once did).
TEST(SocketcanBackend, AReadWithoutAWriteNeverFeedsTheDrivesWatchdog) {
  tools::EmulatorConfig cfg = bench::bench_emulator_config();
  cfg.command_timeout_ns = 50'000'000;
  bench::EmulatorThread emu(cfg);
  hal::SocketcanHardware hw(backend_config());
  ASSERT_TRUE(hw.start()) << hw.error();
  hal::Feedback fb;
  hal::Command cmd;
  hal::TimeNs t = 0;
  ASSERT_NO_FATAL_FAILURE(enable_all(hw, fb, cmd, t));
  const std::uint64_t commands_before = hw.stats().commands;
  const std::uint64_t polls_before = hw.stats().polls;
  // Reads only, for at least twice the watchdog's 50 ms (each waits feedback_wait, 20 ms).
  const auto t0 = std::chrono::steady_clock::now();
  int reads = 0;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(100) || reads < 5) {
    t += 1'000'000;
    EXPECT_EQ(hw.read(t, fb), hal::IoStatus::kNoData) << "nothing was asked, nothing is fresh";
    for (const auto& j : fb.joints) EXPECT_FALSE(j.fresh);
    ++reads;
    // Nothing outstanding, so the read returns at once: pace it like a loop would.
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_EQ(hw.stats().commands, commands_before) << "no frame went out for the reads";
  EXPECT_EQ(hw.stats().polls, polls_before);
  EXPECT_EQ(hw.stats().skipped_polls, static_cast<std::uint64_t>(reads));
  EXPECT_EQ(fb.joints[0].status & hal::status::kReady, 0) << "silent for feedback_timeout_cycles reads: lost";
  // The same enabling command again: the drives answer with the watchdog's latched timeout.
  ASSERT_EQ(hw.write(t, t + 1'000'000, cmd), hal::IoStatus::kOk);
  t += 1'000'000;
  ASSERT_EQ(hw.read(t, fb), hal::IoStatus::kOk);
  for (const auto& j : fb.joints) {
    EXPECT_NE(j.faults & hal::drive_fault::kCommandTimeout, 0) << "the watchdog saw no command for > 50 ms";
    EXPECT_EQ(j.status & hal::status::kEnabled, 0);
  }
  hw.stop();
  emu.stop();
  int timeouts = 0;
  for (const auto& i : emu.drives().injections()) timeouts += i.what.rfind("command-timeout:", 0) == 0 ? 1 : 0;
  EXPECT_EQ(timeouts, 3);
}

// A drive that powers up with a latched hardware fault keeps it through the NMT reset: start()
// refuses it, naming the drive and the fault, and nothing is ever enabled.
TEST(SocketcanBackend, StartRefusesADriveThatBootsWithALatchedFault) {
  tools::EmulatorConfig cfg = bench::bench_emulator_config();
  cfg.faults.boot_faults.push_back(tools::parse_boot_fault("knee:overtemperature"));
  bench::EmulatorThread emu(cfg);
  hal::SocketcanHardware hw(backend_config());
  EXPECT_FALSE(hw.start());
  const std::string e = hw.error();
  EXPECT_NE(e.find("drive knee (node 2"), std::string::npos) << e;
  EXPECT_NE(e.find("latched fault overtemperature"), std::string::npos) << e;
  EXPECT_EQ(e.find("hip"), std::string::npos) << e;
  emu.stop();
  EXPECT_EQ(emu.drives().stats().resets, 3u) << "the reset went to every drive";
  for (const auto& c : emu.drives().commands()) EXPECT_EQ(c.enable_mask, 0) << "nothing was enabled";
  EXPECT_EQ(emu.drives().faults(1), hal::drive_fault::kOvertemperature);
}

TEST(SocketcanBackend, StartFailsNamingTheMissingDrive) {
  tools::EmulatorConfig cfg = bench::bench_emulator_config();
  cfg.faults.silence.push_back(tools::parse_joint_at("knee", false, false));  // never comes up
  bench::EmulatorThread emu(cfg);
  hal::SocketcanHardware hw(backend_config());
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_FALSE(hw.start());
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const std::string e = hw.error();
  EXPECT_NE(e.find("knee"), std::string::npos) << e;
  EXPECT_NE(e.find("node 2"), std::string::npos) << e;
  EXPECT_EQ(e.find("hip"), std::string::npos) << e;
  EXPECT_LT(s, 3.0) << "the handshake wait is bounded by start_timeout";
  emu.stop();
  // Nothing may have been enabled, nor even started: no NMT start without all three.
  EXPECT_EQ(emu.drives().stats().cycles, 0u);
  EXPECT_EQ(emu.drives().nmt_state(0), hal::NmtState::kPreOperational);
}

TEST(SocketcanBackend, StartFailsWithoutAnyDrive) {
  hal::SocketcanConfig c = backend_config();
  c.start_timeout_ns = 200'000'000;
  hal::SocketcanHardware hw(c);
  EXPECT_FALSE(hw.start());
  EXPECT_NE(std::string(hw.error()).find("hip"), std::string::npos) << hw.error();
  hal::Feedback fb;
  EXPECT_EQ(hw.read(0, fb), hal::IoStatus::kError) << "not started: no data";
}

class RawTx {
 public:
  RawTx() {
    fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(::if_nametoindex(bench::vcan_iface().c_str()));
    ok_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
  }
  ~RawTx() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return ok_; }
  void send(canid_t id, const std::uint8_t* data, std::uint8_t len) {
    can_frame f{};
    f.can_id = id;
    f.len = len;
    std::memcpy(f.data, data, len);
    ASSERT_EQ(::write(fd_, &f, sizeof(f)), static_cast<ssize_t>(sizeof(f)));
  }
  void send(const hal::CanFrame& f) { send(f.id, f.data, f.len); }

 private:
  int fd_ = -1;
  bool ok_ = false;
};


TEST(SocketcanBackend, ReadJudgesEveryFrame) {
  hal::SocketcanHardware hw(bench::played_backend_config());
  ASSERT_NO_FATAL_FAILURE(bench::start_then_play_the_drives(hw));
  const hal::DriveProtocol p(hw.config().can);
  RawTx tx;
  ASSERT_TRUE(tx.ok());
  auto feedback = [&](hal::Joint j, std::uint8_t seq) {
    hal::FeedbackMessage m;
    m.joint = j;
    m.sequence = seq;
    m.status = hal::status::kReady;
    m.encoder_counts = 1000 + seq;
    hal::CanFrame f;
    EXPECT_EQ(p.encode_feedback(m, f), hal::EncodeResult::kOk);
    return f;
  };
  hal::Feedback fb;
  ASSERT_EQ(hw.write(0, 1'000'000, hal::Command{}), hal::IoStatus::kOk);
  const std::uint8_t seq = hw.last_sequence();
  tx.send(feedback(hal::Joint::kHip, static_cast<std::uint8_t>(seq - 2)));  // late: stale
  tx.send(feedback(hal::Joint::kHip, seq));
  tx.send(feedback(hal::Joint::kHip, seq));  // again: duplicate
  tx.send(feedback(hal::Joint::kKnee, seq));
  const std::uint8_t short_fb[7]{};
  tx.send(hw.config().can.drives[2].feedback_id, short_fb, 7);  // malformed: DLC 7
  const std::uint8_t err[8]{};
  tx.send(CAN_ERR_FLAG | CAN_ERR_CRTL, err, 8);
  const auto before = hw.tracker_stats();
  EXPECT_EQ(hw.read(1'000'000, fb), hal::IoStatus::kOk);  // ankle never answers: waits 20 ms
  EXPECT_TRUE(fb.joints[0].fresh);
  EXPECT_EQ(fb.joints[0].encoder_counts, 1000 + seq);
  EXPECT_TRUE(fb.joints[1].fresh);
  EXPECT_FALSE(fb.joints[2].fresh);
  EXPECT_EQ(hw.tracker_stats().stale - before.stale, 1u);
  EXPECT_EQ(hw.tracker_stats().duplicate - before.duplicate, 1u);
  EXPECT_EQ(fb.link_errors, 2u) << "one malformed frame, one error frame";
  EXPECT_EQ(hw.stats().late_reads, 1u);
  // Two more reads without the ankle: lost after can.yaml's 3 cycles, status cleared.
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(hw.write(0, 1'000'000, hal::Command{}), hal::IoStatus::kOk);
    tx.send(feedback(hal::Joint::kHip, hw.last_sequence()));
    tx.send(feedback(hal::Joint::kKnee, hw.last_sequence()));
    hw.read(2'000'000, fb);
    EXPECT_EQ((fb.joints[2].status & hal::status::kReady) == 0, k == 1) << "read " << k + 2;
  }
  EXPECT_EQ(fb.link_errors, 0u);
  hw.stop();
}

// The new signals through the real socket (filters included): the due joint-sensor frame is
// awaited and lands in the HAL, one sampled at an older command does not, and the STO bit
// of any drive's feedback is the HAL's e-stop.
TEST(SocketcanBackend, JointSensorFramesAndTheStoBitReachTheHal) {
  hal::SocketcanHardware hw(bench::played_backend_config());
  ASSERT_NO_FATAL_FAILURE(bench::start_then_play_the_drives(hw));
  const hal::DriveProtocol p(hw.config().can);
  const int period = hw.config().can.joint_sensor_period_cycles;
  RawTx tx;
  ASSERT_TRUE(tx.ok());
  auto answer = [&](std::uint8_t seq, std::uint16_t ankle_status) {
    for (hal::Joint j : {hal::Joint::kHip, hal::Joint::kKnee, hal::Joint::kAnkle}) {
      hal::FeedbackMessage m;
      m.joint = j;
      m.sequence = seq;
      m.status = j == hal::Joint::kAnkle ? ankle_status : hal::status::kReady | hal::status::kMotorPower;
      hal::CanFrame f;
      ASSERT_EQ(p.encode_feedback(m, f), hal::EncodeResult::kOk);
      tx.send(f);
    }
  };
  auto sensor = [&](std::size_t joint, std::uint8_t seq, std::uint16_t raw) {
    hal::JointSensorMessage m;
    m.joint = static_cast<hal::Joint>(joint);
    m.sequence = seq;
    m.raw = raw;
    m.ok = true;
    hal::CanFrame f;
    EXPECT_EQ(p.encode_joint_sensor(m, f), hal::EncodeResult::kOk);
    tx.send(f);
  };
  // Commands until one makes the knee's joint sensor due.
  hal::Feedback fb;
  std::uint8_t seq = 0;
  // period + 1: across the 255 -> 0 wrap the schedule has one interval a cycle longer.
  for (int k = 0; k < period + 1; ++k) {
    ASSERT_EQ(hw.write(0, 1'000'000, hal::Command{}), hal::IoStatus::kOk);
    seq = hw.last_sequence();
    if (seq % period == 1) break;
    answer(seq, hal::status::kReady | hal::status::kMotorPower);
    if (seq % period == 0) sensor(0, seq, 100);
    if (seq % period == 2) sensor(2, seq, 300);
    ASSERT_EQ(hw.read(1'000'000, fb), hal::IoStatus::kOk);
  }
  ASSERT_EQ(seq % period, 1);
  const auto late_before = hw.stats().late_reads;
  const hal::TimeNs t_sent = bench::realtime_now_ns();
  answer(seq, hal::status::kReady | hal::status::kMotorPower);
  sensor(1, seq, 12345);
  ASSERT_EQ(hw.read(2'000'000, fb), hal::IoStatus::kOk);
  const hal::TimeNs since_sent_ns = bench::realtime_now_ns() - t_sent;
  EXPECT_EQ(hw.stats().late_reads, late_before) << "every awaited frame came";
  EXPECT_TRUE(fb.joints[1].joint_sensor_fresh);
  EXPECT_EQ(fb.joints[1].joint_sensor_raw, 12345);
  EXPECT_TRUE(fb.joints[1].joint_sensor_ok);
  EXPECT_LT(fb.joints[1].joint_sensor_time_ns, 2'000'000) << "its frame's arrival, before the read";
  EXPECT_GE(fb.joints[1].joint_sensor_time_ns, 2'000'000 - since_sent_ns);
  EXPECT_FALSE(fb.joints[0].joint_sensor_fresh);
  EXPECT_FALSE(fb.estop_pressed);

  // Next command (the ankle's turn): its joint sensor comes from the previous command (stale),
  // and the ankle reports STO: the e-stop.
  ASSERT_EQ(hw.write(0, 1'000'000, hal::Command{}), hal::IoStatus::kOk);
  seq = hw.last_sequence();
  const auto stale_before = hw.tracker_stats().joint_sensor_stale;
  answer(seq, hal::status::kSafeTorqueOff);
  sensor(2, static_cast<std::uint8_t>(seq - 1), 999);
  ASSERT_EQ(hw.read(3'000'000, fb), hal::IoStatus::kOk);  // waits feedback_wait for the due one
  EXPECT_EQ(hw.tracker_stats().joint_sensor_stale - stale_before, 1u);
  EXPECT_EQ(hw.stats().late_reads, late_before + 1);
  EXPECT_FALSE(fb.joints[2].joint_sensor_fresh);
  EXPECT_NE(fb.joints[2].joint_sensor_raw, 999);
  EXPECT_TRUE(fb.joints[2].fresh) << "the feedback itself was on time";
  EXPECT_TRUE(fb.estop_pressed);
  EXPECT_NE(fb.joints[2].status & hal::status::kSafeTorqueOff, 0);
  EXPECT_EQ(hw.decode_stats().rejected(), 0u);
  hw.stop();
}

// The SDO server over the wire, bytes as CiA 301 lays them out: an upload of 1018h:4 from the
// knee (node 2, request 0x602) answered on 0x582 with its serial, an object that does not exist
// aborted with 0x06020000.
TEST(SocketcanBackend, TheDrivesSdoServerAnswersOnTheWire) {
  bench::EmulatorThread emu(bench::bench_emulator_config());
  hal::CanSocket rx;
  const std::uint32_t ids[] = {0x582};
  ASSERT_TRUE(rx.open(bench::vcan_iface(), ids));
  RawTx tx;
  ASSERT_TRUE(tx.ok());
  auto ask = [&](std::initializer_list<std::uint8_t> req) {
    std::uint8_t d[8]{};
    std::copy(req.begin(), req.end(), d);
    tx.send(0x602, d, 8);
    hal::RawCanFrame f;
    for (int k = 0; k < 100; ++k) {
      if (rx.receive(f) == hal::CanIo::kDone) return std::vector<std::uint8_t>(f.data, f.data + f.len);
      rx.wait_readable(20'000'000);
    }
    return std::vector<std::uint8_t>{};
  };
  // Serial 1002 = 0x000003EA, little-endian.
  EXPECT_EQ(ask({0x40, 0x18, 0x10, 0x04}), (std::vector<std::uint8_t>{0x43, 0x18, 0x10, 0x04, 0xEA, 0x03, 0x00, 0x00}));
  EXPECT_EQ(ask({0x40, 0x00, 0x20, 0x00}), (std::vector<std::uint8_t>{0x80, 0x00, 0x20, 0x00, 0x00, 0x00, 0x02, 0x06}));
  emu.stop();
  EXPECT_EQ(emu.drives().stats().sdo_requests, 2u);
}

}  // namespace
}  // namespace llrr
