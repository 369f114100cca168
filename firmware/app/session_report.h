#pragma once
// What a session leaves behind: summary.json, the PNG plots, and the stdout report.
// Not real-time.
#include <string>

#include "firmware/app/session.h"

namespace llrr::firmware {

// summary.json's text (schema: firmware/README.md).
std::string summary_json(const SessionResult& r);
// Writes, each atomically: DIR/fault_windows.csv (when there was a fault), when `plots` and
// this session wrote DIR/telemetry.csv DIR/angles.png, currents.png, voltages.png (through
// gnuplot), and last DIR/summary.json. Adds the files written to r.files. An output that
// cannot be written is an error (note_write_failure: exit 3 unless refused or a fault);
// gnuplot missing or failing on its script is a warning, never a failed session.
void write_session_files(const std::string& dir, SessionResult& r, bool plots);
// A few human-readable lines for stdout.
std::string format_session_report(const SessionResult& r);

}  // namespace llrr::firmware
