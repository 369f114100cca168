#pragma once
// Runs EmulatedDrives on a CAN interface: receive, answer, keep the heartbeats going.
// Used by llrr-drive-emu's main() and, in a thread, by the bench tests. Not real-time
// (it is the far side of the bus), but it never blocks longer than its next duty.
#include <atomic>
#include <cstdint>
#include <string>

#include "hal/socketcan/can_socket.h"
#include "host_tools/drive_emu/emulated_drives.h"

namespace llrr::tools {

struct RunnerOptions {
  std::string iface = "vcan0";
  double exit_after_idle_s = 0.0;  // > 0: return once no frame came for this long after a command
  const std::atomic<bool>* stop = nullptr;  // return when it becomes true (checked every 10 ms)
  std::atomic<bool>* ready = nullptr;  // set once the socket is open and the boot-up messages are sent
};

struct RunnerResult {
  bool ok = false;
  std::string error;        // when !ok
  std::uint64_t send_failures = 0;  // frames the TX queue refused for 10 ms
};

// Opens its own socket (filters: NMT, command, SYNC, the drives' SDO requests), boots the drives and serves them
// until the stop flag or the idle limit. Blocks.
RunnerResult run_emulator(EmulatedDrives& drives, const RunnerOptions& options);

}  // namespace llrr::tools
