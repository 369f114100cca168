#include "hal/socketcan/socketcan_hardware.h"

#include <time.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>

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
  std::array<std::uint32_t, 4 * kJointCount> ids{};
  for (std::size_t j = 0; j < kJointCount; ++j) {
    ids[4 * j] = config_.can.drives[j].feedback_id;
    ids[4 * j + 1] = config_.can.drives[j].emcy_id;
    ids[4 * j + 2] = config_.can.drives[j].heartbeat_id;
    ids[4 * j + 3] = config_.can.drives[j].joint_sensor_id;
  }
  if (!socket_.open(config_.iface, ids, config_.rcvbuf_bytes)) return fail(socket_.error());
  tracker_.reset();
  stats_ = {};
  decode_stats_ = {};
  round_trip_.clear();
  pending_link_errors_ = 0;
  seen_error_frames_ = 0;
  seen_overflows_ = 0;
  rx_failed_ = false;
  last_cmd_ = Command{};
  outstanding_ = false;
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

  // 1. Every drive alive: any heartbeat but boot-up (which announces PRE-OPERATIONAL next).
  auto alive = [this](std::size_t j) { return tracker_.heard(j) && tracker_.nmt_state(j) != NmtState::kBootUp; };
  if (!wait_until([&] { return first_missing(alive) < 0; }, config_.start_timeout_ns)) {
    const auto j = static_cast<std::size_t>(first_missing(alive));
    return fail(drive_name(j) + ": no heartbeat within " + std::to_string(timeout_ms) + " ms" +
                (tracker_.heard(j) ? " (only its boot-up message)" : "") + "; is it powered and on this bus?");
  }
  // 2. NMT start, then every drive must report OPERATIONAL.
  if (!send_nmt(NmtCommand::kStart)) return fail("cannot send NMT start");
  auto operational = [this](std::size_t j) { return tracker_.nmt_state(j) == NmtState::kOperational; };
  if (!wait_until([&] { return first_missing(operational) < 0; }, config_.start_timeout_ns)) {
    const auto j = static_cast<std::size_t>(first_missing(operational));
    return fail(drive_name(j) + ": still " + nmt_state_name(tracker_.nmt_state(j)) + " " +
                std::to_string(timeout_ms) + " ms after NMT start");
  }
  tracker_.require_operational(true);
  // 3. One disabled zero-duty command: every drive answers, ready and fault-free.
  if (!send_command(Command{}, config_.start_timeout_ns)) return fail("cannot send the first command");
  if (!wait_until([this] { return tracker_.all_answered(); }, config_.start_timeout_ns)) {
    const auto j = static_cast<std::size_t>(first_missing([this](std::size_t k) { return tracker_.answered(k); }));
    return fail(drive_name(j) + ": OPERATIONAL but no feedback to the first command within " +
                std::to_string(timeout_ms) + " ms");
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const JointFeedback& s = tracker_.last(j);
    if ((s.status & status::kReady) == 0 || s.faults != 0) {
      char bits[64];
      std::snprintf(bits, sizeof bits, " (status 0x%02X, faults 0x%02X)", s.status, s.faults);
      return fail(drive_name(j) + ": not healthy" + bits + "; clear its faults before a session");
    }
  }
  // Anything counted during the handshake (a stray error frame) is not the loop's business.
  pending_link_errors_ = 0;
  started_ = true;
  error_.clear();
  return true;
}

bool SocketcanHardware::send_nmt(NmtCommand c) noexcept {
  CanFrame f;
  if (protocol_.encode_nmt(NmtMessage{c, 0}, f) != EncodeResult::kOk) return false;
  const RawCanFrame raw = to_raw_frame(f);
  const TimeNs until = mono_ns() + config_.start_timeout_ns;
  for (;;) {
    const CanIo r = socket_.send(raw);
    if (r == CanIo::kDone) return true;
    if (r == CanIo::kError || mono_ns() >= until) return false;
    socket_.wait_writable(until - mono_ns());
  }
}

bool SocketcanHardware::send_command(const Command& cmd, TimeNs budget_ns) noexcept {
  Command safe = cmd;
  for (JointCommand& j : safe.joints) {
    if (!std::isfinite(j.duty)) {
      j.duty = 0.0f;
      j.enable = false;
    }
    j.duty = std::clamp(j.duty, -1.0f, 1.0f);
  }
  sequence_ = next_sequence(sequence_);
  CanFrame f;
  // Cannot fail after the clamp above; a zero command is the fallback all the same.
  if (protocol_.encode_command(safe, sequence_, f) != EncodeResult::kOk) {
    safe = Command{};
    (void)protocol_.encode_command(safe, sequence_, f);
  }
  last_cmd_ = safe;
  // Answers to this sequence are fresh from now on, sent or not: a command lost here must
  // show up as missing feedback, never as the previous answers being current.
  tracker_.command_sent(sequence_);
  outstanding_ = true;
  ++stats_.commands;
  const RawCanFrame raw = to_raw_frame(f);
  const TimeNs until = mono_ns() + (budget_ns > 0 ? budget_ns : 0);
  for (;;) {
    last_tx_realtime_ns_ = realtime_ns();
    const CanIo r = socket_.send(raw);
    if (r == CanIo::kDone) return true;
    if (r == CanIo::kError || mono_ns() >= until) break;
    ++stats_.tx_retries;
    socket_.wait_writable(until - mono_ns());
  }
  ++stats_.tx_failures;
  ++pending_link_errors_;
  return false;
}

void SocketcanHardware::handle(const RawCanFrame& raw) noexcept {
  if (raw.error) {
    ++stats_.error_frames;
    ++pending_link_errors_;
    return;
  }
  const CanFrame f = to_can_frame(raw);
  DecodedFrame d;
  if (protocol_.decode(f, d, decode_stats_) != DecodeResult::kOk) {
    ++stats_.malformed;
    ++pending_link_errors_;
    return;
  }
  switch (d.type.kind) {
    case FrameKind::kFeedback: tracker_.on_feedback(d.feedback, raw.rx_time_ns); break;
    case FrameKind::kEmcy: tracker_.on_emcy(d.emcy); break;
    case FrameKind::kHeartbeat: tracker_.on_heartbeat(d.heartbeat); break;
    case FrameKind::kJointSensor: tracker_.on_joint_sensor(d.joint_sensor); break;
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
    ++stats_.polls;
    (void)send_command(last_cmd_, config_.feedback_wait_ns);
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

  const int fresh = tracker_.close_read(now, out);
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
  if (!started_) return IoStatus::kError;
  const auto budget = static_cast<TimeNs>(config_.tx_retry_budget * static_cast<double>(deadline - now));
  return send_command(cmd, budget) ? IoStatus::kOk : IoStatus::kError;
}

void SocketcanHardware::stop() {
  if (!socket_.is_open()) return;
  if (started_) {
    // The loop's last write has no read after it: take its answers first, so the shutdown
    // commands go out one at a time like every other (bounded, as in read()).
    if (outstanding_) collect(mono_ns() + config_.feedback_wait_ns, kMaxFramesPerRead);
    // Zero duty first (the bridge, if still on, holds the motor at 0 V), then disable until
    // the drives confirm; each step waits for its answers, bounded.
    Command zero = last_cmd_;
    for (JointCommand& j : zero.joints) j.duty = 0.0f;
    (void)send_command(zero, config_.feedback_wait_ns);
    collect(mono_ns() + config_.feedback_wait_ns, kMaxFramesPerRead);
    for (int i = 0; i < kStopCommands; ++i) {
      (void)send_command(Command{}, config_.feedback_wait_ns);
      collect(mono_ns() + config_.feedback_wait_ns, kMaxFramesPerRead);
      bool any_enabled = false;
      for (std::size_t j = 0; j < kJointCount; ++j) {
        any_enabled = any_enabled || !tracker_.answered(j) || (tracker_.last(j).status & status::kEnabled) != 0;
      }
      if (!any_enabled) break;
    }
    (void)send_nmt(NmtCommand::kStop);
  }
  outstanding_ = false;
  started_ = false;
  socket_.close();
}

}  // namespace llrr::hal
