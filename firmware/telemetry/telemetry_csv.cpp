#include "firmware/telemetry/telemetry_csv.h"

#include <charconv>

namespace llrr::firmware {
namespace {

// Appends ",VALUE" (t_s: "VALUE") in printf's form for the precision; to_chars with a precision is
// specified as printf with the matching conversion. A value too wide for its field (only a
// corrupted t_s could be) falls back to the shortest form, which always fits.
class RowFormatter {
 public:
  explicit RowFormatter(char* out) : begin_(out), p_(out) {}
  void fixed(double v, int precision) { number(v, std::chars_format::fixed, precision, 40); }
  void general(double v, int precision) {
    *p_++ = ',';
    number(v, std::chars_format::general, precision, 24);
  }
  void integer(unsigned long v) {
    *p_++ = ',';
    p_ = std::to_chars(p_, p_ + 24, v).ptr;
  }
  std::size_t finish() {
    *p_++ = '\n';
    return static_cast<std::size_t>(p_ - begin_);
  }

 private:
  void number(double v, std::chars_format fmt, int precision, int room) {
    const auto r = std::to_chars(p_, p_ + room, v, fmt, precision);
    p_ = r.ec == std::errc{} ? r.ptr : std::to_chars(p_, p_ + 32, v).ptr;
  }
  char* begin_;
  char* p_;
};

}  // namespace

std::string telemetry_csv_header() {
  std::string h = "t_s,state,overrun,compute_ns";
  auto group = [&h](const char* prefix, const char* unit) {
    for (int j = 1; j <= 3; ++j) {
      h += ',';
      h += prefix;
      h += std::to_string(j);
      if (unit[0] != '\0') {
        h += '_';
        h += unit;
      }
    }
  };
  group("q_ref", "rad");
  group("qd_ref", "rad_s");
  group("q", "rad");
  group("qd", "rad_s");
  group("i", "A");
  group("u", "V");
  group("duty", "");
  group("drive_status", "");
  group("drive_faults", "");
  h += ",fault_bits";
  group("q_joint", "rad");
  return h;
}

// Widest row: t_s 40 + 3 integers of <= 11 + 15 doubles of <= 25 + 9 floats of <= 25 + 7
// integers of <= 11 + '\n' = 40 + 33 + 375 + 225 + 77 + 1 = 751 < kTelemetryCsvRowMaxChars.
std::size_t format_telemetry_csv_row(char* out, const TelemetryRecord& r) noexcept {
  RowFormatter f(out);
  f.fixed(r.t_s, 6);
  f.integer(r.state);
  f.integer(r.overrun ? 1u : 0u);
  f.integer(r.compute_ns);
  for (double v : r.q_ref_rad) f.general(v, 7);
  for (double v : r.qd_ref_rad_s) f.general(v, 7);
  for (double v : r.q_rad) f.general(v, 7);
  for (double v : r.qd_rad_s) f.general(v, 7);
  for (float v : r.current_A) f.general(static_cast<double>(v), 5);
  for (double v : r.voltage_V) f.general(v, 5);
  for (float v : r.duty) f.general(static_cast<double>(v), 5);
  for (auto v : r.drive_status) f.integer(v);
  for (auto v : r.drive_faults) f.integer(v);
  f.integer(r.fault_bits);
  for (double v : r.q_joint_rad) f.general(v, 7);
  return f.finish();
}

bool write_telemetry_csv_row(std::FILE* f, const TelemetryRecord& r) {
  char row[kTelemetryCsvRowMaxChars];
  const std::size_t n = format_telemetry_csv_row(row, r);
  return std::fwrite(row, 1, n, f) == n;
}

}  // namespace llrr::firmware
