#include "hal/socketcan/socketcan_hardware.h"

#include <time.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

#include "hal/can_protocol/emcy_codes.h"
#include "hal/can_protocol/sdo.h"
#include "hal/can_protocol/sequence.h"
#include "hal/socketcan/frame_convert.h"

namespace llrr::hal {
namespace {

constexpr int kMaxFramesPerRead = 64;  // 3 answers + heartbeats/EMCYs; more means a flood
constexpr int kStopCommands = 3;

TimeNs clock_ns(clockid_t id) noexcept {
  timespec ts{};
  ::clock_gettime(id, &ts);
  return static_cast<TimeNs>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}
TimeNs mono_ns() noexcept { return clock_ns(CLOCK_MONOTONIC); }
TimeNs realtime_ns() noexcept { return clock_ns(CLOCK_REALTIME); }

const char* nmt_state_name(NmtState s) noexcept {
  switch (s) {
    case NmtState::kBootUp: return "boot-up";
    case NmtState::kStopped: return "STOPPED";
    case NmtState::kOperational: return "OPERATIONAL";
    case NmtState::kPreOperational: return "PRE-OPERATIONAL";
  }
  return "unknown";
}

}  // namespace

SocketcanHardware::SocketcanHardware(const SocketcanConfig& config)
    : config_(config),
      protocol_(config.can),
      tracker_(config.can.feedback_timeout_cycles, config.can.joint_sensor_period_cycles) {}

SocketcanHardware::~SocketcanHardware() { stop(); }

std::string SocketcanHardware::drive_name(std::size_t j) const {
  char buf[96];
  const DriveBusConfig& d = config_.can.drives[j];
  std::snprintf(buf, sizeof buf, "drive %s (node %u, feedback 0x%03X, heartbeat 0x%03X)", kJointNames[j],
                static_cast<unsigned>(d.node_id), static_cast<unsigned>(d.feedback_id),
                static_cast<unsigned>(d.heartbeat_id));
  return buf;
}

bool SocketcanHardware::fail(const std::string& why) {
  error_ = "socketcan " + config_.iface + ": " + why;
  socket_.close();
  started_ = false;
  return false;
}

bool SocketcanHardware::start() {
  stop();
  if (const char* why = check_can_ids(config_.can)) return fail(std::string("bad bus configuration: ") + why);
  std::array<std::uint32_t, 5 * kJointCount> ids{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    ids[5 * j] = config_.can.drives[j].feedback_id;
    ids[5 * j + 1] = config_.can.drives[j].emcy_id;
    ids[5 * j + 2] = config_.can.drives[j].heartbeat_id;
    ids[5 * j + 3] = config_.can.drives[j].joint_sensor_id;
    ids[5 * j + 4] = config_.can.drives[j].sdo_response_id;
  }
  CanSocketOptions so;
  so.rcvbuf_bytes = config_.rcvbuf_bytes;
  so.sndbuf_bytes = config_.sndbuf_bytes;
  so.accept_foreign_formats = true;
  if (!socket_.open(config_.iface, ids, so)) return fail(socket_.error());
  tracker_.reset();
  stats_ = {};
  decode_stats_ = {};
  round_trip_.clear();
  pending_link_errors_ = 0;
  seen_error_frames_ = 0;
  seen_overflows_ = 0;
  rx_failed_ = false;
  tx_failed_ = false;
  bus_off_ = false;
  ack_error_seen_ = false;
  silent_reads_ = 0;
  bus_ = {};
  last_cmd_ = Command{};
  any_enabled_ = false;
  outstanding_ = false;
  shutdown_ = CanShutdownReport{};
  identity_ = {};
  // Start where the drives cannot mistake us for the previous session's last command.
  sequence_ = static_cast<std::uint8_t>(mono_ns() & 0xFF);

  auto wait_until = [this](auto&& done, TimeNs timeout_ns) {
    const TimeNs until = mono_ns() + timeout_ns;
    for (;;) {
      RawCanFrame f;
      while (socket_.receive(f) == CanIo::kDone) handle(f);
      if (done()) return true;
      const TimeNs left = until - mono_ns();
      if (left <= 0) return false;
      socket_.wait_readable(left);
    }
  };
  auto first_missing = [this](auto&& ok) -> int {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      if (!ok(j)) return static_cast<int>(j);
    }
    return -1;
  };
  const int timeout_ms = static_cast<int>(config_.start_timeout_ns / 1'000'000);

  // 1. NMT reset communication to every node, then each drive's boot-up message. Whatever a
  //    drive was doing (OPERATIONAL and enabled for a controller that crashed, STOPPED after
  //    a clean end, just powered), it starts again from PRE-OPERATIONAL with its command
  //    watchdog's latched timeout cleared; its application (hardware faults, counters) keeps
  //    its state, so a latched hardware fault still shows below. Frames queued before the
  //    reset are taken first and forgotten, so only a boot-up sent after it counts.
  {
    RawCanFrame f;
    while (socket_.receive(f) == CanIo::kDone) handle(f);
  }
  tracker_.reset();
  if (!send_nmt(NmtCommand::kResetCommunication)) return fail("cannot send NMT reset communication");
  auto booted = [this](std::size_t j) { return tracker_.booted(j); };
  if (!wait_until([&] { return first_missing(booted) < 0; }, config_.start_timeout_ns)) {
    const auto j = static_cast<std::size_t>(first_missing(booted));
    return fail(drive_name(j) + ": no boot-up message within " + std::to_string(timeout_ms) +
                " ms of NMT reset communication" + (tracker_.heard(j) ? " (only other heartbeats)" : "") +
                "; is it powered and on this bus?");
  }
  // 2. Each drive's identity (1018h sub 1..4) by SDO, one expedited upload at a time, each
  //    bounded by sdo_timeout: a drive that cannot say what it is does not run a session.
  for (std::size_t j = 0; j < kJointCount; ++j) {
    DriveIdentity id;
    id.node_id = config_.can.drives[j].node_id;
    std::uint32_t* fields[] = {&id.vendor_id, &id.product_code, &id.revision, &id.serial};
    for (std::uint8_t sub = 1; sub <= 4; ++sub) {
      std::string why;
      if (!sdo_upload(j, sdo::kIdentity, sub, *fields[sub - 1], why)) {
        return fail(drive_name(j) + ": identity 1018h:" + std::to_string(sub) + " not read by SDO: " + why);
      }
    }
    id.read = true;
    identity_[j] = id;
  }
  // 3. NMT start, then every drive must report OPERATIONAL. The boot-up message already says
  //    PRE-OPERATIONAL (CiA 301 sends it on entering that state), so no "enter
  //    pre-operational" is needed in between.
  if (!send_nmt(NmtCommand::kStart)) return fail("cannot send NMT start");
  auto operational = [this](std::size_t j) { return tracker_.nmt_state(j) == NmtState::kOperational; };
  if (!wait_until([&] { return first_missing(operational) < 0; }, config_.start_timeout_ns)) {
    const auto j = static_cast<std::size_t>(first_missing(operational));
    return fail(drive_name(j) + ": still " + nmt_state_name(tracker_.nmt_state(j)) + " " +
                std::to_string(timeout_ms) + " ms after NMT start");
  }
  tracker_.require_operational(true);
  tracker_.set_heartbeat_consumer(static_cast<TimeNs>(config_.can.heartbeat_consumer_ms) * 1'000'000);
  // 4. One disabled zero-duty command: every drive answers, ready and fault-free.
  if (send_command(Command{}) != CanIo::kDone) return fail("cannot send the first command");
  if (!wait_until([this] { return tracker_.all_answered(); }, config_.start_timeout_ns)) {
    const auto j = static_cast<std::size_t>(first_missing([this](std::size_t k) { return tracker_.answered(k); }));
    return fail(drive_name(j) + ": OPERATIONAL but no feedback to the first command within " +
                std::to_string(timeout_ms) + " ms");
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const JointFeedback& s = tracker_.last(j);
    if (s.faults != 0) {
      std::string names;
      for (std::uint16_t bit = 1; bit != 0 && bit <= kAllDriveFaults; bit = static_cast<std::uint16_t>(bit << 1)) {
        if ((s.faults & bit) != 0) names += (names.empty() ? "" : ", ") + std::string(drive_fault_name(bit));
      }
      char bits[64];
      std::snprintf(bits, sizeof bits, " (faults 0x%02X, status 0x%02X)", s.faults, s.status);
      return fail(drive_name(j) + ": latched fault " + names + bits +
                  " after NMT reset communication, which clears only the command timeout; clear the drive's "
                  "fault at the drive before a session");
    }
    if ((s.status & status::kReady) == 0) {
      char bits[64];
      std::snprintf(bits, sizeof bits, " (status 0x%02X, faults 0x%02X)", s.status, s.faults);
      return fail(drive_name(j) + ": not ready" + bits + "; is its motor power on and its STO input closed?");
    }
  }
  if (bus_off_) return fail("the interface is bus-off; restart it (ip link set " + config_.iface + " type can restart)");
  // Anything counted during the handshake (a stray error frame) is not the loop's business.
  pending_link_errors_ = 0;
  tx_failed_ = false;
  started_ = true;
  error_.clear();
  return true;
}

bool SocketcanHardware::sdo_upload(std::size_t j, std::uint16_t index, std::uint8_t sub, std::uint32_t& value,
                                   std::string& why) {
  CanFrame f;
  if (protocol_.encode_sdo_request(sdo::upload_request(static_cast<Joint>(j), index, sub), f) != EncodeResult::kOk) {
    why = "cannot encode the request";
    return false;
  }
  sdo_ = SdoWait{};
  sdo_.active = true;
  sdo_.joint = j;
  sdo_.index = index;
  sdo_.sub_index = sub;
  if (!send_blocking(to_raw_frame(f))) {
    why = "cannot send the request";
    return false;
  }
  const TimeNs until = mono_ns() + config_.sdo_timeout_ns;
  for (;;) {
    RawCanFrame r;
    while (!sdo_.done && socket_.receive(r) == CanIo::kDone) handle(r);
    if (sdo_.done) break;
    const TimeNs left = until - mono_ns();
    if (left <= 0) break;
    socket_.wait_readable(left);
  }
  sdo_.active = false;
  char buf[128];
  if (!sdo_.done) {
    std::snprintf(buf, sizeof buf, "no answer within %lld ms", static_cast<long long>(config_.sdo_timeout_ns / 1'000'000));
    why = buf;
    return false;
  }
  switch (sdo_.result) {
    case sdo::UploadResult::kValue: value = sdo_.value; return true;
    case sdo::UploadResult::kAborted:
      std::snprintf(buf, sizeof buf, "abort 0x%08X (%s)", sdo_.value, sdo::abort_text(sdo_.value));
      why = buf;
      return false;
    case sdo::UploadResult::kMalformed:
    case sdo::UploadResult::kOther: break;
  }
  why = "the answer is not an expedited upload";
  return false;
}

bool SocketcanHardware::send_nmt(NmtCommand c) noexcept {
  CanFrame f;
  if (protocol_.encode_nmt(NmtMessage{c, 0}, f) != EncodeResult::kOk) return false;
  return send_blocking(to_raw_frame(f));
}

bool SocketcanHardware::send_blocking(const RawCanFrame& raw) noexcept {
  // Not real-time (start/stop): a full TX path is retried after a 1 ms sleep, never by
  // polling for POLLOUT, which does not signal room in the interface's queue.
  const TimeNs until = mono_ns() + config_.start_timeout_ns;
  for (;;) {
    const CanIo r = socket_.send(raw);
    if (r == CanIo::kDone) return true;
    if (r == CanIo::kError || mono_ns() >= until) return false;
    const timespec ms{0, 1'000'000};
    ::clock_nanosleep(CLOCK_MONOTONIC, 0, &ms, nullptr);
  }
}

CanIo SocketcanHardware::send_command(const Command& cmd) noexcept {
  Command safe = cmd;
  bool substituted = false;
  for (JointCommand& j : safe.joints) {
    // The codec refuses what it cannot encode rather than clamp it; the controller already
    // saturates, so a duty outside [-1, 1] here is rounding at most, and a non-finite one is
    // a bug upstream: that joint goes out disabled at zero, counted (an advisory).
    if (!std::isfinite(j.duty)) {
      j.duty = 0.0f;
      j.enable = false;
      substituted = true;
    }
    j.duty = std::clamp(j.duty, -1.0f, 1.0f);
  }
  if (substituted) {
    ++stats_.unencodable;
    ++pending_link_errors_;
  }
  sequence_ = next_sequence(sequence_);
  CanFrame f;
  // Cannot fail after the substitution above; a zero command is the fallback all the same.
  if (protocol_.encode_command(safe, sequence_, f) != EncodeResult::kOk) {
    safe = Command{};
    (void)protocol_.encode_command(safe, sequence_, f);
  }
  last_cmd_ = safe;
  any_enabled_ = false;
  for (const JointCommand& j : safe.joints) any_enabled_ = any_enabled_ || j.enable;
  // Answers to this sequence are fresh from now on, sent or not: a command lost here must
  // show up as missing feedback, never as the previous answers being current.
  tracker_.command_sent(sequence_);
  outstanding_ = true;
  ++stats_.commands;
  const RawCanFrame raw = to_raw_frame(f);
  last_tx_realtime_ns_ = realtime_ns();
  // One attempt: the cycle never waits for TX room (see write()).
  const CanIo r = socket_.send(raw);
  if (r == CanIo::kDone) return r;
  // No round trip for a command that never went out.
  last_tx_realtime_ns_ = 0;
  ++pending_link_errors_;
  if (r == CanIo::kWouldBlock) {
    ++stats_.tx_drops;
  } else {
    ++stats_.tx_failures;
    tx_failed_ = true;
  }
  return r;
}

void SocketcanHardware::set_bus_state(CanBusState st) noexcept {
  if (st == bus_.state) return;
  bus_.state = st;
  ++bus_.state_changes;
  if (static_cast<int>(st) > static_cast<int>(bus_.worst)) bus_.worst = st;
}

// The per-class rules (README.md "Error frames"): only bus-off and no-ACK can become faults.
void SocketcanHardware::on_error_frame(const CanErrorInfo& e) noexcept {
  if (e.has_counters) {
    bus_.max_tec = std::max(bus_.max_tec, e.tx_error_count);
    bus_.max_rec = std::max(bus_.max_rec, e.rx_error_count);
  }
  if (e.lost_arbitration) ++bus_.lost_arbitration;  // normal arbitration: not an error
  if (e.warning) ++bus_.warning;
  if (e.passive) ++bus_.passive;
  if (e.protocol) ++bus_.protocol;
  if (e.controller_other) ++bus_.controller;
  if (e.transceiver) ++bus_.transceiver;
  if (e.tx_timeout) ++bus_.tx_timeout;
  if (e.bus_error_only) ++bus_.other;
  if (e.no_ack) {
    ++bus_.no_ack;
    ack_error_seen_ = true;
  }
  if (e.restarted) {
    ++bus_.restarted;
    bus_off_ = false;
    set_bus_state(CanBusState::kActive);
  }
  if (e.back_to_active && !bus_off_) set_bus_state(CanBusState::kActive);
  if (e.warning && !bus_off_) set_bus_state(CanBusState::kWarning);
  if (e.passive && !bus_off_) set_bus_state(CanBusState::kPassive);
  if (e.bus_off) {
    ++bus_.bus_off;
    bus_off_ = true;
    set_bus_state(CanBusState::kBusOff);
  }
  // Advisories: everything but lost arbitration (normal) and the two fault classes, which
  // reach the supervisor as link_faults instead.
  if (e.warning || e.passive || e.protocol || e.controller_other || e.transceiver || e.tx_timeout ||
      e.bus_error_only) {
    ++pending_link_errors_;
  }
}

void SocketcanHardware::handle(const RawCanFrame& raw) noexcept {
  if (raw.error) {
    ++stats_.error_frames;
    on_error_frame(raw.err);
    return;
  }
  if (raw.extended) ++rx_extended_;
  if (raw.remote) ++rx_remote_;
  CanFrame f = to_can_frame(raw);
  // An FD frame is never part of the protocol: the codec rejects it as kUnsupported.
  if (raw.fd) f.fd = true;
  DecodedFrame d;
  if (protocol_.decode(f, d, decode_stats_) != DecodeResult::kOk) {
    ++stats_.malformed;
    ++pending_link_errors_;
    return;
  }
  switch (d.type.kind) {
    case FrameKind::kFeedback: tracker_.on_feedback(d.feedback, raw.rx_time_ns); break;
    case FrameKind::kEmcy: tracker_.on_emcy(d.emcy); break;
    case FrameKind::kHeartbeat: tracker_.on_heartbeat(d.heartbeat, mono_ns()); break;
    case FrameKind::kJointSensor: tracker_.on_joint_sensor(d.joint_sensor, raw.rx_time_ns); break;
    case FrameKind::kSdoResponse:
      // Only start-up asks: an answer nobody waits for (or for another object) is ignored.
      if (sdo_.active && !sdo_.done && static_cast<std::size_t>(d.sdo.joint) == sdo_.joint) {
        int bytes = 0;
        const sdo::UploadResult r = sdo::read_upload_response(d.sdo, sdo_.index, sdo_.sub_index, sdo_.value, bytes);
        if (r != sdo::UploadResult::kOther) {
          sdo_.result = r;
          sdo_.done = true;
        }
      } else {
        ++stats_.unexpected;
      }
      break;
    default: ++stats_.unexpected; break;  // the filters let only the four kinds above through
  }
}

void SocketcanHardware::collect(TimeNs until_mono_ns, int max_frames) noexcept {
  int taken = 0;
  for (;;) {
    RawCanFrame f;
    CanIo r = CanIo::kDone;
    while (taken < max_frames && (r = socket_.receive(f)) == CanIo::kDone) {
      handle(f);
      ++taken;
    }
    if (r == CanIo::kError) {
      rx_failed_ = true;
      return;
    }
    if (taken >= max_frames) {
      ++stats_.drain_capped;
      return;
    }
    if (tracker_.all_answered()) return;
    const TimeNs left = until_mono_ns - mono_ns();
    if (left <= 0) {
      ++stats_.late_reads;
      return;
    }
    socket_.wait_readable(left);
  }
}

IoStatus SocketcanHardware::read(TimeNs now, Feedback& out) noexcept {
  if (!started_) {
    for (JointFeedback& j : out.joints) j.fresh = false;
    return IoStatus::kError;
  }
  if (!outstanding_) {
    // Nothing outstanding: the drives only answer commands. While every drive is commanded
    // disabled (start-up, referencing, after a release) a poll is a disabled zero-duty
    // command with the next sequence: it cannot keep a bridge on, so the drives' watchdog
    // loses nothing. Once the last command enabled a drive, a read without a write sends
    // nothing and finds nothing fresh (a miss towards feedback_timeout_cycles): re-sending
    // that command would feed the watchdog with a command the controller no longer gave.
    if (!any_enabled_) {
      ++stats_.polls;
      (void)send_command(Command{});
    } else {
      ++stats_.skipped_polls;
    }
  }
  collect(mono_ns() + config_.feedback_wait_ns, kMaxFramesPerRead);
  outstanding_ = false;

  bool all = true;
  TimeNs last_rx = 0;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    all = all && tracker_.answered(j);
    last_rx = std::max(last_rx, tracker_.answer_rx_time_ns(j));
  }
  if (all && last_rx > 0 && last_tx_realtime_ns_ > 0) round_trip_.add(last_rx - last_tx_realtime_ns_);

  // Arrival times onto the loop's clock: the frame's age on CLOCK_REALTIME (kernel stamp to
  // now) subtracted from `now`. A wall-clock step backwards makes ages 0 (no worse than
  // stamping at the read); a step forwards makes samples look old (stale: fail-safe).
  // The heartbeat consumer runs on the wall clock the drives produce their heartbeats on.
  if (config_.can.heartbeat_consumer_ms > 0) tracker_.check_heartbeats(mono_ns());
  const int fresh = tracker_.close_read(now, out, config_.arrival_times ? realtime_ns() : 0);
  bool any_answer = false;
  for (std::size_t j = 0; j < kJointCount; ++j) any_answer = any_answer || out.joints[j].fresh;
  // No-ACK: the drives' ACK is what every frame we send needs; no ACK and no answer for as
  // many reads as the feedback timeout means no drive is on the bus.
  if (any_answer) {
    silent_reads_ = 0;
    ack_error_seen_ = false;
  } else if (silent_reads_ < config_.can.feedback_timeout_cycles) {
    ++silent_reads_;
  }
  out.link_faults = 0;
  if (bus_off_) out.link_faults |= link_fault::kBusOff;
  if (ack_error_seen_ && silent_reads_ >= config_.can.feedback_timeout_cycles) out.link_faults |= link_fault::kNoAck;
  if (tx_failed_ || rx_failed_) out.link_faults |= link_fault::kTransport;
  tx_failed_ = false;
  // Frames the kernel dropped for us are lost answers or lost EMCYs: a link problem.
  const CanSocketStats& ss = socket_.stats();
  if (ss.rx_overflows != seen_overflows_) {
    const std::uint64_t n = ss.rx_overflows - seen_overflows_;
    stats_.rx_overflows += n;
    pending_link_errors_ += static_cast<std::uint32_t>(std::min<std::uint64_t>(n, 1000));
    seen_overflows_ = ss.rx_overflows;
  }
  out.link_errors = pending_link_errors_;
  pending_link_errors_ = 0;
  if (rx_failed_) {
    rx_failed_ = false;
    return IoStatus::kError;
  }
  return fresh > 0 ? IoStatus::kOk : IoStatus::kNoData;
}

IoStatus SocketcanHardware::write(TimeNs now, TimeNs deadline, const Command& cmd) noexcept {
  (void)now;
  (void)deadline;  // nothing waits: a send either queues at once or the frame is dropped
  if (!started_) return IoStatus::kError;
  switch (send_command(cmd)) {
    case CanIo::kDone: return IoStatus::kOk;
    case CanIo::kWouldBlock: return IoStatus::kNoData;
    case CanIo::kError: break;
  }
  return IoStatus::kError;
}

bool SocketcanHardware::can_report(CanBusReport& out) const noexcept {
  out = CanBusReport{};
  for (std::size_t i = 0; i < out.decode.size() && i < decode_stats_.by_result.size(); ++i) {
    out.decode[i] = decode_stats_.by_result[i];
  }
  const CanSocketStats& ss = socket_.stats();
  out.rx_extended = rx_extended_;
  out.rx_remote = rx_remote_;
  out.rx_fd = ss.rx_fd;
  out.error_frames = stats_.error_frames;
  out.err_bus_off = bus_.bus_off;
  out.err_no_ack = bus_.no_ack;
  out.err_lost_arbitration = bus_.lost_arbitration;
  out.err_warning = bus_.warning;
  out.err_passive = bus_.passive;
  out.err_protocol = bus_.protocol;
  out.err_controller = bus_.controller;
  out.err_transceiver = bus_.transceiver;
  out.err_tx_timeout = bus_.tx_timeout;
  out.err_restarted = bus_.restarted;
  out.err_other = bus_.other;
  out.max_tx_error_count = bus_.max_tec;
  out.max_rx_error_count = bus_.max_rec;
  out.bus_state_changes = bus_.state_changes;
  out.bus_state = bus_.state;
  out.worst_bus_state = bus_.worst;
  out.rx_overflows = ss.rx_overflows;
  out.tx_frames = ss.tx_frames;
  out.tx_drops = stats_.tx_drops;
  out.tx_retries = 0;
  out.tx_errors = stats_.tx_failures;
  out.round_trips = round_trip_.count();
  out.round_trip_p50_us = 1e-3 * static_cast<double>(round_trip_.percentile_ns(0.50));
  out.round_trip_p99_us = 1e-3 * static_cast<double>(round_trip_.percentile_ns(0.99));
  out.round_trip_max_us = 1e-3 * static_cast<double>(round_trip_.max_ns());
  out.shutdown = shutdown_;
  out.drives = identity_;
  return true;
}

void SocketcanHardware::stop() {
  if (!socket_.is_open()) return;
  if (started_) {
    shutdown_ = CanShutdownReport{};
    shutdown_.ran = true;
    // The loop's last write has no read after it: take its answers first, so the shutdown
    // commands go out one at a time like every other (bounded, as in read()).
    if (outstanding_) collect(mono_ns() + config_.feedback_wait_ns, kMaxFramesPerRead);
    // Zero duty first (the bridge, if still on, holds the motor at 0 V), then disable until
    // the drives confirm; each step waits for its answers, bounded.
    Command zero = last_cmd_;
    for (JointCommand& j : zero.joints) j.duty = 0.0f;
    (void)send_command(zero);
    collect(mono_ns() + config_.feedback_wait_ns, kMaxFramesPerRead);
    std::uint8_t unconfirmed = 0;
    for (int i = 0; i < kStopCommands; ++i) {
      (void)send_command(Command{});
      ++shutdown_.disable_commands;
      collect(mono_ns() + config_.feedback_wait_ns, kMaxFramesPerRead);
      unconfirmed = 0;
      for (std::size_t j = 0; j < kJointCount; ++j) {
        if (!tracker_.answered(j) || (tracker_.last(j).status & status::kEnabled) != 0) {
          unconfirmed = static_cast<std::uint8_t>(unconfirmed | (1u << j));
        }
      }
      if (unconfirmed == 0) break;
    }
    shutdown_.unconfirmed_mask = unconfirmed;
    shutdown_.nmt_stop_sent = send_nmt(NmtCommand::kStop);
    // NMT stop turns every bridge off whatever the answers said; what stays unconfirmed is
    // reported (error(), can_report().shutdown), never waited for longer.
    if (unconfirmed != 0 || !shutdown_.nmt_stop_sent) {
      std::string who;
      for (std::size_t j = 0; j < kJointCount; ++j) {
        if ((unconfirmed >> j) & 1u) who += (who.empty() ? "" : ", ") + drive_name(j);
      }
      error_ = "socketcan " + config_.iface + ": stop: " +
               (who.empty() ? std::string() : who + " did not confirm disabled after " +
                                                   std::to_string(shutdown_.disable_commands) + " disabled commands; ") +
               (shutdown_.nmt_stop_sent ? "NMT stop sent" : "NMT stop could not be sent");
    }
  }
  outstanding_ = false;
  started_ = false;
  socket_.close();
}

}  // namespace llrr::hal
