#include "host_tools/drive_emu/emulator_runner.h"

#include <time.h>

#include <algorithm>
#include <array>
#include <vector>

#include "hal/socketcan/frame_convert.h"

namespace llrr::tools {
namespace {

hal::TimeNs mono_ns() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<hal::TimeNs>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

constexpr hal::TimeNs kStopCheckNs = 10'000'000;
constexpr hal::TimeNs kSendRetryNs = 10'000'000;

}  // namespace

RunnerResult run_emulator(EmulatedDrives& drives, const RunnerOptions& o) {
  RunnerResult result;
  hal::CanSocket socket;
  const hal::CanConfig& can = drives.protocol_config();
  std::array<std::uint32_t, 3 + hal::kJointCount> ids{hal::kNmtId, can.command_id, can.sync_id};
  for (std::size_t j = 0; j < hal::kJointCount; ++j) ids[3 + j] = can.drives[j].sdo_request_id;
  if (!socket.open(o.iface, ids)) {
    result.error = socket.error();
    return result;
  }
  std::vector<hal::CanFrame> out;
  out.reserve(64);
  auto flush = [&] {
    for (const hal::CanFrame& f : out) {
      const hal::RawCanFrame raw = hal::to_raw_frame(f);
      const hal::TimeNs until = mono_ns() + kSendRetryNs;
      hal::CanIo r;
      while ((r = socket.send(raw)) == hal::CanIo::kWouldBlock && mono_ns() < until) {
        socket.wait_writable(until - mono_ns());
      }
      if (r != hal::CanIo::kDone) ++result.send_failures;
    }
    out.clear();
  };

  drives.boot(mono_ns(), out);
  flush();
  if (o.ready != nullptr) o.ready->store(true);
  hal::TimeNs last_frame_ns = mono_ns();
  const auto idle_ns = static_cast<hal::TimeNs>(o.exit_after_idle_s * 1e9);
  for (;;) {
    if (o.stop != nullptr && o.stop->load(std::memory_order_relaxed)) break;
    hal::TimeNs now = mono_ns();
    if (idle_ns > 0 && drives.any_command() && now - last_frame_ns > idle_ns) break;
    const hal::TimeNs wait = std::clamp<hal::TimeNs>(drives.next_due_ns() - now, 0, kStopCheckNs);
    socket.wait_readable(wait);
    hal::RawCanFrame raw;
    while (socket.receive(raw) == hal::CanIo::kDone) {
      now = mono_ns();
      last_frame_ns = now;
      drives.on_frame(hal::to_can_frame(raw), now, out);
      // Heartbeats and the command timeout keep their time while frames keep coming: a
      // receive queue that never empties must not hold them back.
      if (now >= drives.next_due_ns()) drives.tick(now, out);
      flush();  // answer each command before looking at the next: lockstep
    }
    drives.tick(mono_ns(), out);
    flush();
  }
  result.ok = true;
  return result;
}

}  // namespace llrr::tools
