#pragma once
// llrr-firmware's plots: it runs the host tool llrr-report (host_tools/report/) on the session
// folder once the session has written it, as a separate program found next to its own
// executable, so the controller's code never links a plotter. Not real-time.
#include <string>
#include <vector>

namespace llrr::firmware {

// Runs `llrr-report DIR` (its output goes to this process's stdout/stderr) and waits.
// Returns a warning to record, or "" when the report was written.
std::string run_report_tool(const std::string& dir);

}  // namespace llrr::firmware
