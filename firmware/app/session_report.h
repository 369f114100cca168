#pragma once
// What a session leaves behind: summary.json, fault_windows.csv and the stdout report (the
// plots come from the host tool llrr-report, host_tools/report/).
// Not real-time.
#include <string>

#include "firmware/app/session_core.h"

namespace llrr::firmware {

// summary.json's text (schema: firmware/README.md).
std::string summary_json(const SessionResult& r);
// Writes, each atomically: DIR/fault_windows.csv (when there was a fault), and last
// DIR/summary.json. Adds the files written to r.files. An output that cannot be written is an
// error (note_write_failure: exit 3 unless refused or a fault).
void write_session_files(const std::string& dir, SessionResult& r);
// A few human-readable lines for stdout.
std::string format_session_report(const SessionResult& r);

}  // namespace llrr::firmware
