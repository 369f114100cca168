#include "firmware/app/session_records.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

namespace llrr::firmware {
namespace {

std::string seconds(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", t);
  return buf;
}

}  // namespace

void configure_records(TelemetryOptions& t, const BoardConfig& board, bool realtime) {
  t.wait_when_full = !realtime;
  if (realtime && board.loop.fifo_priority > 1) {
    t.writer_fifo_priority = std::min(kWriterFifoPriority, board.loop.fifo_priority - 1);
  }
  t.fault_window.before_records = static_cast<std::size_t>(std::ceil(kFaultWindowBefore_s * board.loop.rate_hz));
  t.fault_window.after_records = static_cast<std::size_t>(std::ceil(kFaultWindowAfter_s * board.loop.rate_hz));
}

std::optional<std::string> ring_sizing_warning(std::size_t ring_capacity, double rate_hz) {
  const double poll_s = std::chrono::duration<double>(TelemetryWriter::kRealtimePoll).count();
  const double needed = 2.0 * poll_s * rate_hz;
  if (static_cast<double>(ring_capacity) >= needed) return std::nullopt;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "telemetry.ring_capacity %zu holds %g ms of records at %g Hz, less than twice the writer's %g ms "
                "polling period: records will be lost (fault windows are kept)",
                ring_capacity, static_cast<double>(ring_capacity) / rate_hz * 1e3, rate_hz, poll_s * 1e3);
  return std::string(buf);
}

std::string describe_telemetry_loss(const SessionResult& r) {
  if (r.telemetry_dropped == 0 && r.fault_window_lost == 0) return {};
  std::string s;
  if (r.telemetry_dropped > 0) {
    s = std::to_string(r.telemetry_dropped) + " of " + std::to_string(r.telemetry_dropped + r.telemetry_written) +
        " telemetry records lost (ring of " + std::to_string(r.telemetry_ring_capacity) + " full) at t =";
    const std::size_t shown = std::min<std::size_t>(r.telemetry_dropped_intervals.size(), 5);
    for (std::size_t k = 0; k < shown; ++k) {
      const DropInterval& d = r.telemetry_dropped_intervals[k];
      s += (k == 0 ? " " : ", ") + seconds(d.t_first_s) + ".." + seconds(d.t_last_s) + " s";
    }
    if (r.telemetry_dropped_intervals.size() > shown) {
      s += " and " + std::to_string(r.telemetry_dropped_intervals.size() - shown) + " more intervals";
    }
    s += r.fault_windows.empty() ? "" : "; the fault windows are complete (fault_windows.csv)";
  }
  if (r.fault_window_lost > 0) {
    s += (s.empty() ? "" : "; ") + std::to_string(r.fault_window_lost) +
         " records of fault windows lost (more faults than fault-window slots)";
  }
  return s;
}

void note_telemetry_loss(SessionResult& r) {
  const std::string loss = describe_telemetry_loss(r);
  if (loss.empty()) return;
  r.warnings.push_back(loss);
  if (r.end == SessionEnd::kCompleted) {
    r.end = SessionEnd::kTelemetryLost;
    r.reason = loss;  // llrr-firmware prints the reason of every session that did not complete
  } else {
    std::fprintf(stderr, "llrr-firmware: warning: %s\n", loss.c_str());
  }
}

void note_write_failure(SessionResult& r, const std::string& error) {
  // The loss was to be this session's reason; the write error takes its place, so say it here.
  if (r.end == SessionEnd::kTelemetryLost) std::fprintf(stderr, "llrr-firmware: warning: %s\n", r.reason.c_str());
  std::fprintf(stderr, "llrr-firmware: error: %s\n", error.c_str());
  r.warnings.push_back(error);
  if (r.end == SessionEnd::kCompleted || r.end == SessionEnd::kTelemetryLost) {
    r.end = SessionEnd::kError;
    r.reason = error;
  }
}

}  // namespace llrr::firmware
