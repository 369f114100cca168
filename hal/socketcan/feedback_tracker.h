#pragma once
// What the SocketCAN backend knows about each drive, from the frames it received: the
// latest accepted sample and joint-sensor reading, sequence checks, the per-drive feedback
// timeout, EMCY-latched faults, the e-stop (STO) bit and the NMT state from heartbeats. Pure logic, no socket: unit-testable anywhere.
// Real-time safe: fixed-size state, no allocation, no exceptions.
#include <array>
#include <cstdint>

#include "hal/can_protocol/messages.h"
#include "hal/types.h"

namespace llrr::hal {

struct TrackerStats {
  std::uint64_t fresh = 0;       // samples accepted
  std::uint64_t stale = 0;       // answers to an older command (late): ignored
  std::uint64_t duplicate = 0;   // the same answer again: ignored
  std::uint64_t joint_sensor_fresh = 0;      // joint-sensor samples accepted
  std::uint64_t joint_sensor_stale = 0;      // sampled at an older command: ignored
  std::uint64_t joint_sensor_duplicate = 0;  // the same sample again: ignored
  std::uint64_t emcy = 0;
  std::uint64_t heartbeats = 0;
  std::uint64_t timeouts = 0;    // a drive went N cycles without fresh feedback (edge count)
  std::uint64_t not_operational = 0;  // a heartbeat left OPERATIONAL while running (edges)
  std::uint64_t heartbeat_timeouts = 0;  // a drive's heartbeat older than the consumer time (edges)
};

class FeedbackTracker {
 public:
  // `timeout_cycles`: reads in a row without a fresh sample after which a drive is "lost".
  // `joint_sensor_period_cycles`: the can.yaml schedule (joint_sensor_due()) by which a
  // joint-sensor frame is expected after some answers; 0 expects none.
  explicit FeedbackTracker(int timeout_cycles = 3, int joint_sensor_period_cycles = 0) noexcept
      : timeout_cycles_(timeout_cycles), joint_sensor_period_(joint_sensor_period_cycles) {}

  // Forgets everything (a new session).
  void reset() noexcept;
  // From now on a heartbeat outside OPERATIONAL means the drive does not follow commands,
  // and (with a consumer time) a drive whose heartbeat stops is lost.
  void require_operational(bool on) noexcept { require_operational_ = on; }
  // Heartbeat consumer time (1016h-style); 0: off. Times are the caller's monotonic clock.
  void set_heartbeat_consumer(TimeNs consumer_ns) noexcept { heartbeat_consumer_ns_ = consumer_ns; }
  // Marks lost every drive whose last heartbeat (on_heartbeat's time) is older than the
  // consumer time at `now_ns`; a new heartbeat clears it. Only while require_operational.
  void check_heartbeats(TimeNs now_ns) noexcept;
  bool heartbeat_lost(std::size_t joint) const noexcept { return joints_[joint].heartbeat_lost; }

  // A command with `sequence` went out: answers to it are fresh, to anything older stale.
  void command_sent(std::uint8_t sequence) noexcept;
  std::uint8_t latest_sent() const noexcept { return latest_sent_; }

  // Frame handlers (already decoded and valid). `rx_time_ns` is the kernel receive time.
  void on_feedback(const FeedbackMessage& m, TimeNs rx_time_ns) noexcept;
  void on_emcy(const EmcyMessage& m) noexcept;
  void on_joint_sensor(const JointSensorMessage& m, TimeNs rx_time_ns = 0) noexcept;
  // `mono_ns`: when it arrived, on the clock check_heartbeats() is given (0: not timed).
  void on_heartbeat(const HeartbeatMessage& m, TimeNs mono_ns = 0) noexcept;

  // Every drive has answered the latest command, and each joint-sensor frame its sequence
  // makes due has arrived.
  bool all_answered() const noexcept;
  bool answered(std::size_t joint) const noexcept { return joints_[joint].answered; }

  // Closes one read(): fills `out.joints` (fresh where answered since the previous close;
  // the last sample otherwise; the joint sensor the same way with its own freshness and
  // time), counts misses and marks a drive lost
  // (status 0: neither ready nor enabled) after timeout_cycles misses. `out.estop_pressed`
  // is set when the latest accepted feedback of any drive reports kSafeTorqueOff.
  // Returns how many joints were fresh.
  // A fresh sample's time is its frame's arrival moved onto the loop's clock:
  // now_ns - (rx_clock_now_ns - rx_time_ns), at most now_ns; `now_ns` itself when the frame
  // had no receive time or rx_clock_now_ns is 0 (rx_clock_now_ns: the receive stamps'
  // clock, read at this close).
  int close_read(TimeNs now_ns, Feedback& out, TimeNs rx_clock_now_ns = 0) noexcept;

  // Kernel receive time of joint's accepted answer to the latest command (0 if none).
  TimeNs answer_rx_time_ns(std::size_t joint) const noexcept { return joints_[joint].answer_rx_ns; }
  bool lost(std::size_t joint) const noexcept { return joints_[joint].misses >= timeout_cycles_; }
  bool heard(std::size_t joint) const noexcept { return joints_[joint].heard; }
  // A boot-up message (heartbeat state 0x00) came since reset(): the drive (re)initialised
  // its communication and is PRE-OPERATIONAL (CiA 301 sends boot-up on that transition).
  bool booted(std::size_t joint) const noexcept { return joints_[joint].booted; }
  NmtState nmt_state(std::size_t joint) const noexcept { return joints_[joint].nmt; }
  const JointFeedback& last(std::size_t joint) const noexcept { return joints_[joint].sample; }
  const TrackerStats& stats() const noexcept { return stats_; }

 private:
  struct Joint {
    JointFeedback sample{};      // last accepted, counts extended to int32
    bool have_sample = false;
    std::uint8_t last_answered = 0;
    bool answered = false;       // answered the latest command
    bool fresh_pending = false;  // answered since the last close_read
    bool have_joint_sensor = false;
    std::uint8_t joint_sensor_answered = 0;
    bool joint_sensor_due = false;      // the latest command's sequence selects this joint
    bool joint_sensor_arrived = false;  // ... and its joint-sensor sample has arrived
    bool joint_sensor_pending = false;  // accepted since the last close_read
    TimeNs answer_rx_ns = 0;
    TimeNs joint_sensor_rx_ns = 0;
    int misses = 0;
    std::uint16_t emcy_faults = 0;
    bool heard = false;          // any heartbeat since reset
    bool booted = false;         // a boot-up message since reset
    TimeNs last_heartbeat_ns = 0;
    bool heartbeat_lost = false;
    NmtState nmt = NmtState::kBootUp;
  };

  int timeout_cycles_;
  int joint_sensor_period_;
  bool require_operational_ = false;
  TimeNs heartbeat_consumer_ns_ = 0;
  std::uint8_t latest_sent_ = 0;
  bool sent_any_ = false;
  std::array<Joint, kJointCount> joints_{};
  TrackerStats stats_{};
};

}  // namespace llrr::hal
