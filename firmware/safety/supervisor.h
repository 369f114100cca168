#pragma once
// The safety supervisor: runs every cycle after the controller and before the write, and
// decides whether the controller's output may reach the drives. Lead's draft of the
// contract between the supervisor (h-safety) and the loop (h-runtime); extend, don't rename.
#include <array>
#include <cstdint>

#include "firmware/control/control_types.h"
#include "firmware/safety/fault_codes.h"
#include "hal/types.h"

namespace llrr::firmware {

enum class SafetyState : std::uint8_t {
  kDisabled = 0,  // drives disabled, states readable, no commands
  kEnabled = 1,   // drives enabled, holding the current pose
  kRunning = 2,   // following the exercise
  kStopping = 3,  // controlled stop in progress (soft-stop reference), then disable
  kFault = 4,     // latched: drives disabled, until reset()
};
const char* safety_state_name(SafetyState s) noexcept;

struct JointSafetyLimits {
  double soft_min_rad = -1.0, soft_max_rad = 1.0;  // crossing: controlled stop
  double hard_min_rad = -1.2, hard_max_rad = 1.2;  // crossing: immediate disable
  double velocity_max_rad_s = 3.0;
  double current_max_A = 10.0;
  double tracking_error_max_rad = 0.1;
  double encoder_jump_max_rad = 0.05;  // per sample; above this a step is implausible
};

struct SafetyLimits {
  std::array<JointSafetyLimits, hal::kJointCount> joints{};
  int max_consecutive_overruns = 5;
  int frozen_encoder_cycles = 20;       // unchanged counts while |qd_ref| is clearly nonzero
  double frozen_min_ref_speed_rad_s = 0.05;
  hal::TimeNs stale_timeout_ns = 3'000'000;  // no fresh sample for this long
  hal::TimeNs enable_timeout_ns = 200'000'000;
  double stop_time_s = 0.3;              // a controlled stop must finish within this
};

// Everything the supervisor looks at in one cycle.
struct SupervisorInput {
  hal::TimeNs now_ns = 0;
  const hal::Feedback* feedback = nullptr;  // raw drive data (counts, status, faults, fresh)
  JointState state;                         // estimated
  Reference reference;                      // what the controller was asked to follow
  ControlOutput output;                     // what the controller wants to send
  int consecutive_overruns = 0;
  bool estop = false;
};

struct FaultRecord {
  FaultCode code = FaultCode::kNone;
  std::int8_t joint = -1;  // 0..2, or -1 when not joint-specific
  hal::TimeNs t_ns = 0;
  double value = 0.0;      // the offending measurement (SI), for the log
};

// What the loop must do this cycle.
struct SupervisorVerdict {
  bool drives_enabled = false;     // enable bits to send
  bool output_allowed = false;     // pass the controller output; else zero duty
  bool begin_controlled_stop = false;  // switch the reference to a soft stop now
  bool new_fault = false;
};

}  // namespace llrr::firmware
