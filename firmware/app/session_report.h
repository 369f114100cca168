#pragma once
// What a session leaves behind: summary.json, the PNG plots, and the stdout report.
// Not real-time.
#include <string>

#include "firmware/app/session.h"

namespace llrr::firmware {

// summary.json's text (schema: firmware/README.md).
std::string summary_json(const SessionResult& r);
// Writes DIR/summary.json and, when `plots` and DIR/telemetry.csv exists, DIR/angles.png,
// currents.png, voltages.png (through gnuplot). Adds the files to r.files; a plotting
// failure becomes a warning (printed to stderr), never a failed session.
void write_session_files(const std::string& dir, SessionResult& r, bool plots);
// A few human-readable lines for stdout.
std::string format_session_report(const SessionResult& r);

}  // namespace llrr::firmware
