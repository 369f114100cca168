#include "firmware/safety/drive_enable.h"

namespace llrr::firmware {

namespace {

bool drive_enabled(const hal::JointFeedback& j) noexcept {
  return (j.status & hal::status::kEnabled) != 0 && (j.status & hal::status::kFault) == 0;
}

}  // namespace

DriveEnableSequencer::Poll DriveEnableSequencer::poll(hal::TimeNs now_ns,
                                                      const hal::Feedback* fb) noexcept {
  Poll p;
  if (timer_pending_) {
    started_ns_ = now_ns;
    timer_pending_ = false;
  }
  switch (phase_) {
    case Phase::kDisabled:
      break;
    case Phase::kEnabled:
      p.enable = true;
      break;
    case Phase::kEnabling: {
      p.enable = true;
      std::int8_t laggard = 0;  // with no feedback at all, blame the first drive
      bool all = fb != nullptr;
      if (fb != nullptr) {
        for (std::size_t j = 0; j < hal::kJointCount && all; ++j) {
          if (!drive_enabled(fb->joints[j])) {
            all = false;
            laggard = static_cast<std::int8_t>(j);
          }
        }
      }
      if (all) {
        phase_ = Phase::kEnabled;
        p.became_enabled = true;
      } else if (now_ns - started_ns_ > timeout_ns_) {
        p.timed_out = true;
        p.joint = laggard;
        p.status = fb != nullptr ? fb->joints[static_cast<std::size_t>(laggard)].status : 0;
        p.enable = false;
        begin(Phase::kDisabling);
      }
      break;
    }
    case Phase::kDisabling: {
      std::int8_t laggard = -1;
      if (fb != nullptr) {
        for (std::size_t j = 0; j < hal::kJointCount && laggard < 0; ++j) {
          if ((fb->joints[j].status & hal::status::kEnabled) != 0) laggard = static_cast<std::int8_t>(j);
        }
      }
      if (laggard < 0) {
        phase_ = Phase::kDisabled;
      } else if (now_ns - started_ns_ > timeout_ns_) {
        // The bits stay low; the supervisor's drive-not-disabled check (fault 36) watches the
        // drive from here on, every cycle, for as long as it reports enabled.
        phase_ = Phase::kDisabled;
      }
      break;
    }
  }
  return p;
}

}  // namespace llrr::firmware
