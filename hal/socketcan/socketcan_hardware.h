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
// read() with no command outstanding polls the drives (they only answer commands) with a
// disabled zero-duty command while the last command enabled no drive, and sends nothing once
// one was enabled: re-sending an enabling command would feed the drives' watchdog with a
// command the controller did not give again.
//
// Faults surface through hal::Feedback, for the supervisor to judge:
//   - no fresh answer: fresh = false (sample_time_ns stays at the last fresh sample);
//     after can.yaml feedback_timeout_cycles such reads in a row the drive is "lost":
//     status loses kReady and kEnabled (a silent drive follows nothing we can prove);
//   - a heartbeat outside OPERATIONAL while running: the same status treatment;
//   - EMCY fault bits are OR-ed into JointFeedback::faults (with kFault) until the
//     drive's own error-reset EMCY;
//   - Feedback::estop_pressed: the latest accepted feedback of any drive reports
//     status::kSafeTorqueOff (its STO input is open: the e-stop);
//   - error frames by class (README.md "Error frames"): bus-off sets link_fault::kBusOff
//     until the interface restarts; no-ACK while no drive answers for
//     feedback_timeout_cycles reads sets link_fault::kNoAck; a send or receive error other
//     than a full queue sets link_fault::kTransport; error-warning/passive, protocol and
//     controller errors, RX overflows, dropped commands and rejected frames are advisories
//     counted in Feedback::link_errors; lost arbitration is counted only;
//   - stale (older sequence) and duplicate answers are ignored and counted in stats().
// sample_time_ns of a fresh sample is its frame's kernel arrival time moved onto the loop's
// clock: now - (CLOCK_REALTIME at the read - the frame's SO_TIMESTAMPNS stamp), never
// later than now (config arrival_times; without it, and in virtual time, the read's now). The joint sensor arrives in its own frame on the can.yaml schedule:
// joint_sensor_fresh and joint_sensor_time_ns follow the same rules (fresh only when
// sampled at the latest command), and read() waits for a due one as it waits for the
// feedback.
#include <array>
#include <cstdint>
#include <string>

#include "hal/can_bus_report.h"
#include "hal/can_protocol/drive_protocol.h"
#include "hal/can_protocol/sdo.h"
#include "hal/robot_hardware.h"
#include "hal/socketcan/can_socket.h"
#include "hal/socketcan/feedback_tracker.h"
#include "hal/socketcan/latency_histogram.h"
#include "hal/socketcan/socketcan_config.h"

namespace llrr::hal {

struct SocketcanStats {
  std::uint64_t commands = 0;        // command frames sent or dropped (polls and shutdown included)
  std::uint64_t polls = 0;           // read() sent a disabled zero-duty poll (nothing outstanding, nothing enabled)
  std::uint64_t skipped_polls = 0;   // read() with nothing outstanding after an enabling command: nothing sent
  std::uint64_t unencodable = 0;     // commands with a non-finite duty: that joint sent disabled at zero
  std::uint64_t tx_drops = 0;        // commands dropped: TX path full (EAGAIN/ENOBUFS), never retried
  std::uint64_t tx_failures = 0;     // send errors other than a full TX path
  std::uint64_t malformed = 0;       // frames the codec rejected (DecodeStats has reasons)
  std::uint64_t unexpected = 0;      // valid protocol frames the controller never expects
  std::uint64_t error_frames = 0;
  std::uint64_t rx_overflows = 0;
  std::uint64_t late_reads = 0;      // read() whose wait ended with an answer missing
  std::uint64_t drain_capped = 0;    // read() stopped draining at its frame cap
};

// Error frames by class and the bus state they report (CanBusReport's error fields).
struct BusErrorStats {
  std::uint64_t bus_off = 0, no_ack = 0, lost_arbitration = 0, warning = 0, passive = 0, protocol = 0,
                controller = 0, transceiver = 0, tx_timeout = 0, restarted = 0, other = 0;
  std::uint8_t max_tec = 0, max_rec = 0;
  std::uint64_t state_changes = 0;
  CanBusState state = CanBusState::kActive;
  CanBusState worst = CanBusState::kActive;
};

class SocketcanHardware final : public RobotHardware {
 public:
  // Non-real-time. Nothing is opened until start().
  explicit SocketcanHardware(const SocketcanConfig& config);
  ~SocketcanHardware() override;

  // Non-real-time, blocks up to 3 x start_timeout: opens the socket (filters for the drives'
  // feedback, joint-sensor, EMCY and heartbeat ids; error frames; receive timestamps), sends
  // NMT reset communication to all nodes and waits for every drive's boot-up message, sends
  // NMT start, waits for all three to report OPERATIONAL, then exchanges one disabled
  // zero-duty command and requires every drive to answer ready and fault-free. false with
  // error() naming the drive (joint, node, id) that failed and, for a fault, the fault.
  bool start() override;
  // Non-real-time, idempotent, blocks up to ~5 x feedback_wait: the answers to a command
  // still outstanding, then zero duty (enables as last commanded), then disabled commands
  // until all drives report disabled (at most 3), then NMT stop to every node, then closes
  // the socket. The result is in shutdown(); error() names drives that did not confirm.
  void stop() override;
  // Real-time. With no command outstanding, first polls (disabled zero duty) or, after an
  // enabling command, sends nothing (see above).
  // Waits at most feedback_wait (wall clock) for the answers to the last command
  // (and the joint-sensor frames they make due), draining at most 64 frames. kOk when at least one joint is fresh, kNoData when none,
  // kError when the socket failed (not started, or a receive error).
  IoStatus read(TimeNs now, Feedback& out) noexcept override;
  // Real-time, never waits. Sends the command (sequence + 1) with one non-blocking send.
  // A full TX path (EAGAIN from the small socket buffer, ENOBUFS from the interface's
  // queue) drops it for this cycle: counted (tx_drops, an advisory), not retried, since
  // the next cycle sends a newer command anyway and its answers' absence is what the
  // feedback timeout judges. Duty is clamped to [-1, 1]; a non-finite duty sends that
  // joint disabled at zero (counted: stats().unencodable, an advisory). kOk when sent, kNoData when dropped, kError on a send error.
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
  const BusErrorStats& bus_errors() const noexcept { return bus_; }
  // What the last stop() achieved (also can_report().shutdown; error() names the drives that
  // did not confirm).
  const CanShutdownReport& shutdown() const noexcept { return shutdown_; }
  bool can_report(CanBusReport& out) const noexcept override;
  // Each drive's identity as read by SDO in the last start() (also can_report().drives).
  const std::array<DriveIdentity, kJointCount>& identity() const noexcept { return identity_; }
  // Sequence of the last command sent (answers carrying it are fresh).
  std::uint8_t last_sequence() const noexcept { return sequence_; }

 private:
  CanIo send_command(const Command& cmd) noexcept;
  void on_error_frame(const CanErrorInfo& e) noexcept;
  void set_bus_state(CanBusState s) noexcept;
  // Takes frames until every drive answered the latest command or `until_mono_ns` passes.
  void collect(TimeNs until_mono_ns, int max_frames) noexcept;
  void handle(const RawCanFrame& f) noexcept;
  bool send_nmt(NmtCommand c) noexcept;
  // Not real-time: one send, a full TX path retried after 1 ms sleeps up to start_timeout.
  bool send_blocking(const RawCanFrame& raw) noexcept;
  // Not real-time: one expedited SDO upload from drive j, waiting at most sdo_timeout.
  bool sdo_upload(std::size_t j, std::uint16_t index, std::uint8_t sub, std::uint32_t& value, std::string& why);
  bool fail(const std::string& why);
  std::string drive_name(std::size_t j) const;

  SocketcanConfig config_;
  DriveProtocol protocol_;
  CanSocket socket_;
  FeedbackTracker tracker_;
  Command last_cmd_{};
  bool any_enabled_ = false;  // the last command sent enabled some drive
  CanShutdownReport shutdown_{};
  std::array<DriveIdentity, kJointCount> identity_{};
  struct SdoWait {
    bool active = false;  // an upload is awaited (start-up only)
    bool done = false;
    std::size_t joint = 0;
    std::uint16_t index = 0;
    std::uint8_t sub_index = 0;
    sdo::UploadResult result = sdo::UploadResult::kOther;
    std::uint32_t value = 0;
  } sdo_{};
  std::uint8_t sequence_ = 0;
  bool outstanding_ = false;  // a command went out that no read() has closed yet
  bool started_ = false;
  TimeNs last_tx_realtime_ns_ = 0;
  std::uint32_t pending_link_errors_ = 0;
  std::uint64_t seen_error_frames_ = 0;
  std::uint64_t seen_overflows_ = 0;
  bool rx_failed_ = false;
  bool tx_failed_ = false;
  bool bus_off_ = false;
  bool ack_error_seen_ = false;  // a no-ACK error since the last read with an answer
  int silent_reads_ = 0;         // reads in a row in which no drive answered
  BusErrorStats bus_{};
  std::uint64_t rx_extended_ = 0;
  std::uint64_t rx_remote_ = 0;
  SocketcanStats stats_{};
  DecodeStats decode_stats_{};
  LatencyHistogram round_trip_{};
  std::string error_;
};

}  // namespace llrr::hal
