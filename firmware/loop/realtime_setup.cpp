#include "firmware/loop/realtime_setup.h"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <alloca.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

namespace llrr::firmware {
namespace {

// What the OS refused, summarised in one warning.
class Failures {
 public:
  void add(const char* what, int err) {
    if (!text_.empty()) text_ += ", ";
    text_ += what;
    text_ += " (";
    text_ += std::strerror(err);
    text_ += ")";
  }
  std::string warning() const {
    if (text_.empty()) return {};
    return "real-time setup incomplete, timing will jitter: " + text_ +
           " (run as root or grant CAP_SYS_NICE / CAP_IPC_LOCK and a memlock limit)";
  }

 private:
  std::string text_;
};

// mlockall(MCL_CURRENT | MCL_FUTURE) when asked: pages now and later stay resident.
void lock_memory(const RealtimeRequest& request, RealtimeReport& r, Failures& failed) {
  if (!request.lock_memory) return;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    r.memory_locked = true;
  } else {
    failed.add("mlockall", errno);
  }
}

}  // namespace

RealtimeReport apply_realtime(const RealtimeRequest& request) {
  RealtimeReport r;
  Failures failed;
  auto note = [&failed](const char* what, int err) { failed.add(what, err); };
  lock_memory(request, r, failed);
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
  r.warning = failed.warning();
  return r;
}

namespace {

struct ThreadStart {
  const std::function<void()>* body;
  std::size_t prefault_bytes;
};

void* thread_main(void* arg) {
  const ThreadStart& start = *static_cast<const ThreadStart*>(arg);
  // Touch the stack the loop will use while memory is locked, so its pages are resident
  // before the first cycle (mlockall(MCL_FUTURE) locks them once they exist).
  auto* stack = static_cast<volatile unsigned char*>(alloca(start.prefault_bytes));
  for (std::size_t i = 0; i < start.prefault_bytes; i += 4096) stack[i] = 0;
  (*start.body)();
  return nullptr;
}

}  // namespace

RealtimeReport run_realtime_thread(const RealtimeRequest& request, const std::function<void()>& body,
                                   const RealtimeThreadOptions& options) {
  RealtimeReport r;
  Failures failed;
  auto note = [&failed](const char* what, int err) { failed.add(what, err); };
  lock_memory(request, r, failed);
  const std::size_t prefault = std::min(options.prefault_stack_bytes, options.stack_bytes / 2);
  ThreadStart start{&body, prefault};
  pthread_attr_t attr;
  pthread_attr_init(&attr);
  pthread_attr_setstacksize(&attr, options.stack_bytes);
  if (request.fifo_priority > 0) {
    sched_param sp{};
    sp.sched_priority = request.fifo_priority;
    pthread_attr_setinheritsched(&attr, PTHREAD_EXPLICIT_SCHED);
    pthread_attr_setschedpolicy(&attr, SCHED_FIFO);
    pthread_attr_setschedparam(&attr, &sp);
  }
  if (request.cpu >= 0) {
    cpu_set_t set;
    CPU_ZERO(&set);
    CPU_SET(static_cast<std::size_t>(request.cpu), &set);
    pthread_attr_setaffinity_np(&attr, sizeof(set), &set);
  }
  pthread_t thread{};
  int err = pthread_create(&thread, &attr, thread_main, &start);
  if (err == 0) {
    r.fifo = request.fifo_priority > 0;
    r.pinned = request.cpu >= 0;
  } else if (err == EPERM || err == EINVAL) {
    // Refused scheduling or an absent CPU: run anyway, unprivileged, and say what was missing.
    if (request.fifo_priority > 0) note("SCHED_FIFO", err);
    if (request.cpu >= 0) note("CPU affinity", err);
    pthread_attr_t plain;
    pthread_attr_init(&plain);
    pthread_attr_setstacksize(&plain, options.stack_bytes);
    err = pthread_create(&thread, &plain, thread_main, &start);
    pthread_attr_destroy(&plain);
  }
  pthread_attr_destroy(&attr);
  if (err != 0) {
    note("thread creation", err);
    body();  // last resort: the calling thread, as before
  } else {
    pthread_join(thread, nullptr);
  }
  r.warning = failed.warning();
  return r;
}

}  // namespace llrr::firmware
