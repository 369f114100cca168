#pragma once
// Asks the OS for real-time treatment of the calling (loop) thread: SCHED_FIFO, mlockall and
// CPU affinity. Each is best effort; what failed is summarised in one warning so an
// unprivileged run says so once instead of silently jittering. Not real-time: call before
// the loop starts.
#include <string>

namespace llrr::firmware {

struct RealtimeRequest {
  int fifo_priority = 80;  // 1..99; 0 leaves the scheduler alone
  int cpu = -1;            // pin to this CPU; -1 leaves affinity alone
  bool lock_memory = true;
};

struct RealtimeReport {
  bool fifo = false;
  bool memory_locked = false;
  bool pinned = false;
  std::string warning;  // empty when everything requested was granted
};

RealtimeReport apply_realtime(const RealtimeRequest& request);

}  // namespace llrr::firmware
