#pragma once
// CSV form of TelemetryRecord: one header row with SI units in the column names, one row per
// record. Not real-time (used by the writer thread and tools).
#include <cstdio>
#include <string>

#include "firmware/telemetry/telemetry_record.h"

namespace llrr::firmware {

// "t_s,state,q_ref1_rad,...": joints numbered 1 (hip), 2 (knee), 3 (ankle).
std::string telemetry_csv_header();
// Writes one row (with '\n'); returns false on a write error.
bool write_telemetry_csv_row(std::FILE* f, const TelemetryRecord& r);

}  // namespace llrr::firmware
