#pragma once
// `llrr-controller --check`: is this machine fit to run a session of this board? Each item is
// one PASS / FAIL / INFO line a robot engineer can act on: the CAN interface (up, bit rate as
// can.yaml says, error-active, restart policy, bus-error reporting, TX queue length), the
// real-time grants (SCHED_FIFO at the board's priority, memory locking), the loop CPU's
// frequency governor and the kernel's preemption model.
//
// Split in two so the judgement is testable without a CAN controller: read_target_facts()
// asks the running system (netlink through libsocketcan, sysfs, the scheduler), and
// judge_target() compares those facts with the board. Not real-time: run before a session.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "firmware/config/board_config.h"

namespace llrr::firmware {

struct TargetCheckOptions {
  // A bench machine without a PREEMPT_RT kernel can still check its bus: the kernel line
  // is then INFO, not FAIL. The robot's service never relaxes it.
  bool require_preempt_rt = true;
};

// What the system says. An empty optional: the system could not tell (no such file, no
// such interface, not a CAN controller).
struct TargetFacts {
  std::string iface;
  bool iface_exists = false;
  bool iface_is_can = false;  // ARPHRD_CAN
  bool iface_up = false;
  std::optional<std::uint32_t> bitrate_bps;  // none on virtual CAN (vcan has no bit timing)
  std::optional<int> can_state;              // CAN_STATE_* (linux/can/netlink.h)
  std::optional<std::uint32_t> restart_ms;
  std::optional<bool> berr_reporting;
  std::optional<int> tx_queue_len;
  bool fifo_granted = false;          // SCHED_FIFO at the requested priority was accepted
  std::string fifo_detail;            // why not, or the limit that allowed it
  bool memlock_granted = false;       // mlockall(MCL_CURRENT | MCL_FUTURE) was accepted
  std::string memlock_detail;
  int loop_cpu = -1;                  // the board's loop.cpu (-1: not pinned)
  bool loop_cpu_online = true;
  std::optional<std::string> governor;  // scaling_governor of the loop CPU (none: no cpufreq)
  std::optional<bool> cpu_isolated;     // the loop CPU is in /sys/devices/system/cpu/isolated
  bool preempt_rt = false;            // /sys/kernel/realtime == 1
  std::string kernel;                 // uname -r -v
};

// What the board asks for, taken from the board file and its can.yaml.
struct TargetRequirements {
  std::string iface;
  std::int64_t bitrate_bps = 0;
  int command_timeout_ms = 5;   // the drives' command watchdog
  int fifo_priority = 80;
  int loop_cpu = -1;
  // TX queue bounds, in frames: at least room for the controller's in-flight frames plus a
  // local diagnostic sender; at most what drains within the drives' command timeout, so no
  // command can wait in the queue past the watchdog (tx_queue_bounds()).
  int tx_queue_min = 16;
  int tx_queue_max = 0;
};

// The TX queue length bounds for `bitrate_bps` and `command_timeout_ms`: max is how many
// worst-case 8-byte frames (hal/can_protocol/bus_load.h) the bus sends in the command timeout.
TargetRequirements target_requirements(const BoardConfig& board);
int tx_queue_max_frames(std::int64_t bitrate_bps, int command_timeout_ms) noexcept;

enum class CheckStatus : std::uint8_t { kPass, kFail, kInfo };

struct CheckLine {
  CheckStatus status = CheckStatus::kInfo;
  std::string item;    // e.g. "can0 bitrate"
  std::string detail;  // measured vs wanted, and what to do when it fails
};

struct TargetCheckReport {
  std::vector<CheckLine> lines;
  int failed() const noexcept;
  bool ok() const noexcept { return failed() == 0; }
};

// Reads the facts for `iface`, trying SCHED_FIFO at `fifo_priority` and mlockall on the
// calling thread and undoing both at once.
TargetFacts read_target_facts(const std::string& iface, int fifo_priority, int loop_cpu);

TargetCheckReport judge_target(const TargetRequirements& wanted, const TargetFacts& facts,
                               const TargetCheckOptions& options = {});


// The whole check for a socketcan board (refused with a FAIL line for any other backend).
TargetCheckReport run_target_check(const BoardConfig& board, const TargetCheckOptions& options = {});

// "PASS  can0 up: ...", one line each, then "check: N passed, M failed".
std::string format_report(const TargetCheckReport& report);
const char* check_status_name(CheckStatus s) noexcept;

}  // namespace llrr::firmware
