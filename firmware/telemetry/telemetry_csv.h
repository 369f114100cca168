#pragma once
// CSV form of TelemetryRecord: one header row with SI units in the column names, one row per
// record. Not real-time (used by the writer thread and tools).
#include <cstddef>
#include <cstdio>
#include <string>

#include "firmware/telemetry/telemetry_record.h"

namespace llrr::firmware {

// "t_s,state,q_ref1_rad,...": joints numbered 1 (hip), 2 (knee), 3 (ankle).
std::string telemetry_csv_header();

// Room one row needs at most (every number at its widest), with its '\n'.
inline constexpr std::size_t kTelemetryCsvRowMaxChars = 1024;
// Formats one row (with '\n') into `out`, which must hold kTelemetryCsvRowMaxChars; returns
// its length. printf's "%.6f" for t_s, "%.7g" for angles and speeds, "%.5g" for currents,
// voltages and duties, as integers for the rest; no allocation, no locale, no stdio lock.
std::size_t format_telemetry_csv_row(char* out, const TelemetryRecord& r) noexcept;
// Writes one row (with '\n'); returns false on a write error.
bool write_telemetry_csv_row(std::FILE* f, const TelemetryRecord& r);

}  // namespace llrr::firmware
