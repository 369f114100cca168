#pragma once
// The SocketCAN backend: hal::RobotHardware over one CAN_RAW socket and the LLRR drive
// protocol (hal/can_protocol/PROTOCOL.md). Selected by the board file (backend.type:
// socketcan); the loop, controller and supervisor are the same as with the plant backend.
//
// Timing, once per cycle (the loop reads, computes, then writes; see README.md):
//   write(k): one broadcast command with sequence k.        The drives answer it with one
//   read(k+1): the answers to command k, waiting at most    feedback frame each, carrying k.
//              feedback_wait for any still missing.
// so a sample is one period old when the controller uses it, as with the plant backend.
// read() with no command outstanding (before the loop's first write) re-sends the last
// command (disabled, zero duty, before any write) to get a fresh sample: the drives only
// answer commands.
//
// Faults surface through hal::Feedback, for the supervisor to judge:
//   - no fresh answer: fresh = false (sample_time_ns stays at the last fresh read);
//     after can.yaml feedback_timeout_cycles such reads in a row the drive is "lost":
//     status loses kReady and kEnabled (a silent drive follows nothing we can prove);
//   - a heartbeat outside OPERATIONAL while running: the same status treatment;
//   - EMCY fault bits are OR-ed into JointFeedback::faults (with kFault) until the
//     drive's own error-reset EMCY;
//   - Feedback::estop_pressed: the latest accepted feedback of any drive reports
//     status::kSafeTorqueOff (its STO input is open: the e-stop);
//   - error frames, kernel RX overflows, malformed frames and failed sends are counted
//     in Feedback::link_errors (the supervisor's bus-error bucket);
//   - stale (older sequence) and duplicate answers are ignored and counted in stats().
// sample_time_ns of a fresh sample is the `now` of the read() that took it (the loop's
// clock, which the supervisor compares with); kernel receive timestamps (CLOCK_REALTIME)
// only feed the round-trip statistics. The joint sensor arrives in its own frame on the
// can.yaml schedule: joint_sensor_fresh and joint_sensor_time_ns follow the same rules
// (fresh only when sampled at the latest command), and read() waits for a due one as it
// waits for the feedback.
#include <cstdint>
#include <string>

#include "hal/can_protocol/drive_protocol.h"
#include "hal/robot_hardware.h"
#include "hal/socketcan/can_socket.h"
#include "hal/socketcan/feedback_tracker.h"
#include "hal/socketcan/latency_histogram.h"
#include "hal/socketcan/socketcan_config.h"

namespace llrr::hal {

struct SocketcanStats {
  std::uint64_t commands = 0;        // command frames sent (polls and shutdown included)
  std::uint64_t polls = 0;           // read() re-sent the last command (nothing outstanding)
  std::uint64_t tx_retries = 0;      // send attempts after a full TX queue
  std::uint64_t tx_failures = 0;     // commands not sent by their deadline, or send errors
  std::uint64_t malformed = 0;       // frames the codec rejected (DecodeStats has reasons)
  std::uint64_t unexpected = 0;      // valid protocol frames the controller never expects
  std::uint64_t error_frames = 0;
  std::uint64_t rx_overflows = 0;
  std::uint64_t late_reads = 0;      // read() whose wait ended with an answer missing
  std::uint64_t drain_capped = 0;    // read() stopped draining at its frame cap
};

class SocketcanHardware final : public RobotHardware {
 public:
  // Non-real-time. Nothing is opened until start().
  explicit SocketcanHardware(const SocketcanConfig& config);
  ~SocketcanHardware() override;

  // Non-real-time, blocks up to 3 x start_timeout: opens the socket (filters for the drives'
  // feedback, joint-sensor, EMCY and heartbeat ids; error frames; receive timestamps), waits for a
  // heartbeat of every drive, sends NMT start, waits for all three to report OPERATIONAL,
  // then exchanges one disabled zero-duty command and requires every drive to answer ready
  // and fault-free. false with error() naming the drive (joint, node, id) that failed.
  bool start() override;
  // Non-real-time, idempotent, blocks up to ~5 x feedback_wait: the answers to a command
  // still outstanding, then zero duty (enables as last commanded), then disabled commands
  // until all drives report disabled (at most 3), then NMT stop to every node, then closes
  // the socket.
  void stop() override;
  // Real-time. Waits at most feedback_wait (wall clock) for the answers to the last command
  // (and the joint-sensor frames they make due), draining at most 64 frames. kOk when at least one joint is fresh, kNoData when none,
  // kError when the socket failed (not started, or a receive error).
  IoStatus read(TimeNs now, Feedback& out) noexcept override;
  // Real-time. Sends the command (sequence + 1); a full TX queue is retried until
  // now + tx_retry_budget x (deadline - now) (wall clock), then counted as a link error.
  // Duty is clamped to [-1, 1]; a non-finite duty sends that joint disabled at zero. kOk
  // when sent, kError otherwise.
  IoStatus write(TimeNs now, TimeNs deadline, const Command& cmd) noexcept override;
  const char* name() const noexcept override { return "socketcan"; }
  const char* error() const noexcept override { return error_.c_str(); }

  // For tests and tools (not thread-safe: read between cycles or after stop()).
  const SocketcanStats& stats() const noexcept { return stats_; }
  const TrackerStats& tracker_stats() const noexcept { return tracker_.stats(); }
  const DecodeStats& decode_stats() const noexcept { return decode_stats_; }
  const CanSocketStats& socket_stats() const noexcept { return socket_.stats(); }
  // Command send -> last of its three answers received (CLOCK_REALTIME: send time vs
  // kernel receive timestamp), for every command all three drives answered.
  const LatencyHistogram& round_trip() const noexcept { return round_trip_; }
  const SocketcanConfig& config() const noexcept { return config_; }
  // Sequence of the last command sent (answers carrying it are fresh).
  std::uint8_t last_sequence() const noexcept { return sequence_; }

 private:
  bool send_command(const Command& cmd, TimeNs budget_ns) noexcept;
  // Takes frames until every drive answered the latest command or `until_mono_ns` passes.
  void collect(TimeNs until_mono_ns, int max_frames) noexcept;
  void handle(const RawCanFrame& f) noexcept;
  bool send_nmt(NmtCommand c) noexcept;
  bool fail(const std::string& why);
  std::string drive_name(std::size_t j) const;

  SocketcanConfig config_;
  DriveProtocol protocol_;
  CanSocket socket_;
  FeedbackTracker tracker_;
  Command last_cmd_{};
  std::uint8_t sequence_ = 0;
  bool outstanding_ = false;  // a command went out that no read() has closed yet
  bool started_ = false;
  TimeNs last_tx_realtime_ns_ = 0;
  std::uint32_t pending_link_errors_ = 0;
  std::uint64_t seen_error_frames_ = 0;
  std::uint64_t seen_overflows_ = 0;
  bool rx_failed_ = false;
  SocketcanStats stats_{};
  DecodeStats decode_stats_{};
  LatencyHistogram round_trip_{};
  std::string error_;
};

}  // namespace llrr::hal
