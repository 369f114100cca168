#pragma once
// Asks the OS for real-time treatment of the calling (loop) thread: SCHED_FIFO, mlockall and
// CPU affinity. Each is best effort; what failed is summarised in one warning so an
// unprivileged run says so once instead of silently jittering. Not real-time: call before
// the loop starts.
#include <cstddef>
#include <functional>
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

// Runs `body` on a dedicated thread created with the request's scheduling: SCHED_FIFO at
// fifo_priority (set at creation, not inherited), pinned to cpu, memory locked and
// `prefault_stack_bytes` of its stack touched before `body` starts, so the first cycles take
// no page faults. Blocks until `body` returns. When the thread cannot get SCHED_FIFO (no
// CAP_SYS_NICE, no RLIMIT_RTPRIO), it runs on a normal thread and the report says so, as
// apply_realtime does. Not real-time itself: call it once, before the loop.
struct RealtimeThreadOptions {
  std::size_t stack_bytes = 1u << 20;
  std::size_t prefault_stack_bytes = 256u << 10;
};
RealtimeReport run_realtime_thread(const RealtimeRequest& request, const std::function<void()>& body,
                                   const RealtimeThreadOptions& options = {});

}  // namespace llrr::firmware
