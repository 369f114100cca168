#include "firmware/telemetry/telemetry_csv.h"

namespace llrr::firmware {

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
  return h;
}

bool write_telemetry_csv_row(std::FILE* f, const TelemetryRecord& r) {
  int n = std::fprintf(f, "%.6f,%u,%d,%u", r.t_s, static_cast<unsigned>(r.state), r.overrun ? 1 : 0, r.compute_ns);
  for (double v : r.q_ref_rad) n = n < 0 ? n : std::fprintf(f, ",%.7g", v);
  for (double v : r.qd_ref_rad_s) n = n < 0 ? n : std::fprintf(f, ",%.7g", v);
  for (double v : r.q_rad) n = n < 0 ? n : std::fprintf(f, ",%.7g", v);
  for (double v : r.qd_rad_s) n = n < 0 ? n : std::fprintf(f, ",%.7g", v);
  for (float v : r.current_A) n = n < 0 ? n : std::fprintf(f, ",%.5g", static_cast<double>(v));
  for (double v : r.voltage_V) n = n < 0 ? n : std::fprintf(f, ",%.5g", v);
  for (float v : r.duty) n = n < 0 ? n : std::fprintf(f, ",%.5g", static_cast<double>(v));
  for (auto v : r.drive_status) n = n < 0 ? n : std::fprintf(f, ",%u", static_cast<unsigned>(v));
  for (auto v : r.drive_faults) n = n < 0 ? n : std::fprintf(f, ",%u", static_cast<unsigned>(v));
  if (n >= 0) n = std::fprintf(f, ",%u\n", r.fault_bits);
  return n >= 0;
}

}  // namespace llrr::firmware
