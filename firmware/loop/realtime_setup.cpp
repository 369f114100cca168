#include "firmware/loop/realtime_setup.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace llrr::firmware {

RealtimeReport apply_realtime(const RealtimeRequest& request) {
  RealtimeReport r;
  std::string failed;
  auto note = [&failed](const char* what, int err) {
    if (!failed.empty()) failed += ", ";
    failed += what;
    failed += " (";
    failed += std::strerror(err);
    failed += ")";
  };
  if (request.lock_memory) {
    if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
      r.memory_locked = true;
    } else {
      note("mlockall", errno);
    }
  }
  if (request.fifo_priority > 0) {
    sched_param sp{};
    sp.sched_priority = request.fifo_priority;
    const int err = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp);
    if (err == 0) {
      r.fifo = true;
    } else {
      note("SCHED_FIFO", err);
    }
  }
  if (request.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<std::size_t>(request.cpu), &set);
    const int err = pthread_setaffinity_np(pthread_self(), sizeof(set), &set);
    if (err == 0) {
      r.pinned = true;
    } else {
      note("CPU affinity", err);
    }
  }
  if (!failed.empty()) {
    r.warning = "real-time setup incomplete, timing will jitter: " + failed +
                " (run as root or grant CAP_SYS_NICE / CAP_IPC_LOCK and a memlock limit)";
  }
  return r;
}

}  // namespace llrr::firmware
