#include "hal/socketcan/feedback_tracker.h"

#include "hal/can_protocol/sequence.h"

namespace llrr::hal {

void FeedbackTracker::reset() noexcept {
  joints_ = {};
  latest_sent_ = 0;
  sent_any_ = false;
  require_operational_ = false;
  heartbeat_consumer_ns_ = 0;
  stats_ = {};
}

void FeedbackTracker::command_sent(std::uint8_t sequence) noexcept {
  latest_sent_ = sequence;
  sent_any_ = true;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    Joint& j = joints_[i];
    j.answered = false;
    j.answer_rx_ns = 0;
    j.joint_sensor_due = joint_sensor_due(sequence, joint_sensor_period_, i);
    j.joint_sensor_arrived = false;
  }
}

void FeedbackTracker::on_feedback(const FeedbackMessage& m, TimeNs rx_time_ns) noexcept {
  const auto idx = static_cast<std::size_t>(m.joint);
  if (idx >= kJointCount) return;
  Joint& j = joints_[idx];
  if (!sent_any_) {
    // Nothing asked for it: an answer to another controller's (or a previous run's) command.
    ++stats_.stale;
    return;
  }
  switch (judge_sample(latest_sent_, j.have_sample, j.last_answered, m.sequence)) {
    case SampleVerdict::kDuplicate: ++stats_.duplicate; return;
    case SampleVerdict::kStale: ++stats_.stale; return;
    case SampleVerdict::kFresh: break;
  }
  j.sample.encoder_counts =
      j.have_sample ? extend_encoder_counts(j.sample.encoder_counts, m.encoder_counts) : m.encoder_counts;
  j.sample.current_A = m.current_A;
  j.sample.status = m.status;
  j.sample.faults = m.faults;
  j.have_sample = true;
  j.last_answered = m.sequence;
  j.answered = true;
  j.fresh_pending = true;
  j.answer_rx_ns = rx_time_ns;
  ++stats_.fresh;
}

void FeedbackTracker::on_joint_sensor(const JointSensorMessage& m, TimeNs rx_time_ns) noexcept {
  const auto idx = static_cast<std::size_t>(m.joint);
  if (idx >= kJointCount) return;
  Joint& j = joints_[idx];
  if (!sent_any_) {
    ++stats_.joint_sensor_stale;
    return;
  }
  // Judged like feedback: sampled at an older command is stale, never fresh.
  switch (judge_sample(latest_sent_, j.have_joint_sensor, j.joint_sensor_answered, m.sequence)) {
    case SampleVerdict::kDuplicate: ++stats_.joint_sensor_duplicate; return;
    case SampleVerdict::kStale: ++stats_.joint_sensor_stale; return;
    case SampleVerdict::kFresh: break;
  }
  j.sample.joint_sensor_raw = m.raw;
  j.sample.joint_sensor_ok = m.ok;
  j.have_joint_sensor = true;
  j.joint_sensor_answered = m.sequence;
  j.joint_sensor_arrived = true;
  j.joint_sensor_pending = true;
  j.joint_sensor_rx_ns = rx_time_ns;
  ++stats_.joint_sensor_fresh;
}

void FeedbackTracker::on_emcy(const EmcyMessage& m) noexcept {
  const auto idx = static_cast<std::size_t>(m.joint);
  if (idx >= kJointCount) return;
  ++stats_.emcy;
  // An EMCY usually overtakes the feedback that shows the fault; latch it so the very next
  // read reports it. Only the drive's own "error reset" EMCY clears it again.
  joints_[idx].emcy_faults = m.faults;
}

void FeedbackTracker::on_heartbeat(const HeartbeatMessage& m, TimeNs mono_ns) noexcept {
  const auto idx = static_cast<std::size_t>(m.joint);
  if (idx >= kJointCount) return;
  ++stats_.heartbeats;
  Joint& j = joints_[idx];
  if (require_operational_ && j.nmt == NmtState::kOperational && m.state != NmtState::kOperational) {
    ++stats_.not_operational;
  }
  j.heard = true;
  j.last_heartbeat_ns = mono_ns;
  j.heartbeat_lost = false;
  if (m.state == NmtState::kBootUp) j.booted = true;
  j.nmt = m.state;
}

void FeedbackTracker::check_heartbeats(TimeNs now_ns) noexcept {
  if (heartbeat_consumer_ns_ <= 0 || !require_operational_) return;
  for (Joint& j : joints_) {
    // CiA 301 consumers start timing at the first heartbeat; start-up guarantees one.
    if (j.heartbeat_lost || j.last_heartbeat_ns <= 0) continue;
    if (now_ns - j.last_heartbeat_ns > heartbeat_consumer_ns_) {
      j.heartbeat_lost = true;
      ++stats_.heartbeat_timeouts;
    }
  }
}

bool FeedbackTracker::all_answered() const noexcept {
  for (const Joint& j : joints_) {
    if (!j.answered || (j.joint_sensor_due && !j.joint_sensor_arrived)) return false;
  }
  return true;
}

int FeedbackTracker::close_read(TimeNs now_ns, Feedback& out, TimeNs rx_clock_now_ns) noexcept {
  auto arrival = [&](TimeNs rx_ns) {
    if (rx_ns <= 0 || rx_clock_now_ns <= 0) return now_ns;
    const TimeNs age = rx_clock_now_ns - rx_ns;
    return age > 0 ? now_ns - age : now_ns;
  };
  int fresh = 0;
  bool sto = false;
  for (std::size_t i = 0; i < kJointCount; ++i) {
    Joint& j = joints_[i];
    // The e-stop is judged on what the drive last reported, even once it is lost.
    sto = sto || (j.have_sample && (j.sample.status & status::kSafeTorqueOff) != 0);
    if (j.joint_sensor_pending) {
      j.joint_sensor_pending = false;
      j.sample.joint_sensor_time_ns = arrival(j.joint_sensor_rx_ns);
      j.sample.joint_sensor_fresh = true;
    } else {
      j.sample.joint_sensor_fresh = false;
    }
    JointFeedback f = j.sample;
    if (j.fresh_pending) {
      j.fresh_pending = false;
      j.misses = 0;
      j.sample.sample_time_ns = arrival(j.answer_rx_ns);
      f.sample_time_ns = j.sample.sample_time_ns;
      f.fresh = true;
      ++fresh;
    } else {
      if (j.misses < timeout_cycles_) {
        ++j.misses;
        if (j.misses == timeout_cycles_) ++stats_.timeouts;
      }
      f.fresh = false;
    }
    f.faults = static_cast<std::uint16_t>(f.faults | j.emcy_faults);
    if (f.faults != 0) f.status = static_cast<std::uint16_t>(f.status | status::kFault);
    // A drive we cannot hear, or one that left OPERATIONAL, follows no command: it is
    // neither ready nor enabled as far as the controller may assume.
    const bool not_following = j.misses >= timeout_cycles_ || j.heartbeat_lost ||
                               (require_operational_ && j.nmt != NmtState::kOperational);
    if (not_following) f.status = static_cast<std::uint16_t>(f.status & status::kFault);
    out.joints[i] = f;
  }
  out.estop_pressed = sto;
  return fresh;
}

}  // namespace llrr::hal
