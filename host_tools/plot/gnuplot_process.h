#pragma once
// Runs gnuplot on a script file as a child process (no shell, so paths need no quoting).
#include <string>

namespace llrr::tools::plot {

struct ProcessResult {
  int exit_code = -1;  // -1 if killed by a signal
  std::string output;  // stdout and stderr interleaved
};

// Throws PlotError if the executable cannot be started (e.g. gnuplot not installed).
ProcessResult run_gnuplot(const std::string& executable, const std::string& script_path);

}  // namespace llrr::tools::plot
