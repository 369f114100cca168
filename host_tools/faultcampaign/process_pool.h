#pragma once
// Runs child processes, at most `jobs` at a time, each with its output in a log file and a
// wall-clock timeout after which it is killed (a hang is a finding, not a stuck campaign).
// No shell: arguments go to the child as they are. Not real-time.
#include <functional>
#include <string>
#include <vector>

#include "host_tools/faultcampaign/session_check.h"

namespace llrr::tools::faultcampaign {

struct Job {
  std::vector<std::string> argv;
  std::string log_path;  // stdout and stderr
};

// `next(i)` gives job i (called in order, i < count); `done(i, end)` is called as each ends,
// from the calling thread. Throws std::runtime_error when a child cannot be started.
void run_jobs(std::size_t count, int jobs, double timeout_s, const std::function<Job(std::size_t)>& next,
              const std::function<void(std::size_t, const ProcessEnd&)>& done);

}  // namespace llrr::tools::faultcampaign
