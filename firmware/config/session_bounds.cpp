#include "firmware/config/session_bounds.h"

#include <sys/statvfs.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "firmware/telemetry/telemetry_csv.h"

namespace llrr::firmware {
namespace {

template <typename... Args>
std::string format(const char* fmt, Args... args) {
  char buf[512];
  std::snprintf(buf, sizeof buf, fmt, args...);
  return buf;
}

std::string bytes_text(std::uint64_t b) {
  const double v = static_cast<double>(b);
  if (v >= 1e9) return format("%.1f GB", v * 1e-9);
  if (v >= 1e6) return format("%.1f MB", v * 1e-6);
  if (v >= 1e3) return format("%.1f kB", v * 1e-3);
  return format("%llu B", static_cast<unsigned long long>(b));
}

// The widest text every column can print: 7 (or 5) significant digits with a sign and a
// three-digit exponent, the largest integers, a time beyond any session.
TelemetryRecord widest_record() {
  TelemetryRecord r;
  r.t_s = 999999999.0;
  r.state = std::numeric_limits<std::uint8_t>::max();
  r.overrun = true;
  r.compute_ns = std::numeric_limits<std::uint32_t>::max();
  const double d = -1.2345678e-300;
  const float f = -1.1754944e-38F;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    r.q_ref_rad[j] = r.qd_ref_rad_s[j] = r.q_rad[j] = r.qd_rad_s[j] = r.voltage_V[j] = r.q_joint_rad[j] = d;
    r.current_A[j] = r.duty[j] = f;
    r.drive_status[j] = r.drive_faults[j] = std::numeric_limits<std::uint16_t>::max();
  }
  r.fault_bits = std::numeric_limits<std::uint32_t>::max();
  return r;
}

}  // namespace

std::optional<std::string> session_length_refusal(const BoardConfig& board, double planned_s,
                                                  const std::string& origin) {
  if (planned_s <= board.max_session_s) return std::nullopt;
  return format("session of %.1f s (%s) is longer than max_session_s = %g s in the board file %s; shorten it "
                "with --duration, or raise max_session_s (at most %g s)",
                planned_s, origin.c_str(), board.max_session_s, board.file.c_str(), kMaxSessionCeiling_s);
}

std::uint64_t telemetry_row_bytes_bound() {
  char* buf = nullptr;
  std::size_t size = 0;
  std::FILE* f = open_memstream(&buf, &size);
  if (f == nullptr) std::abort();  // only out of memory
  write_telemetry_csv_row(f, widest_record());
  std::fclose(f);
  std::free(buf);
  return size;
}

std::uint64_t telemetry_size_estimate_bytes(std::uint64_t rows) {
  const std::uint64_t csv = telemetry_csv_header().size() + 1 + rows * telemetry_row_bytes_bound();
  return csv + csv / 20 + (std::uint64_t{16} << 20);
}

std::optional<std::uint64_t> free_disk_bytes(const std::string& dir) {
  struct statvfs s {};
  if (::statvfs(dir.c_str(), &s) != 0) return std::nullopt;
  return static_cast<std::uint64_t>(s.f_bavail) * static_cast<std::uint64_t>(s.f_frsize);
}

std::optional<std::string> telemetry_space_refusal(const std::string& out_dir, std::uint64_t rows,
                                                   std::optional<std::uint64_t> free_bytes) {
  if (!free_bytes) return std::nullopt;
  const std::uint64_t need = telemetry_size_estimate_bytes(rows);
  if (need <= *free_bytes) return std::nullopt;
  return format("the session's records would need up to %s (%llu rows of telemetry.csv x at most %llu bytes, "
                "+ 5 %% + 16 MiB for summary.json and plots) but only %s is free in %s; free some space, "
                "choose another --out or a shorter --duration",
                bytes_text(need).c_str(), static_cast<unsigned long long>(rows),
                static_cast<unsigned long long>(telemetry_row_bytes_bound()), bytes_text(*free_bytes).c_str(),
                out_dir.c_str());
}

}  // namespace llrr::firmware
