#pragma once
// Running a built tool from a test: its exit code, stdout and stderr, captured separately.
#include <sys/types.h>

#include <cstddef>
#include <string>
#include <vector>

namespace llrr::test {

struct CommandResult {
  int exit_code = -1;  // -1 when the command could not be run or did not exit normally
  std::string out;     // stdout
  std::string err;     // stderr
};

// Runs `command` through /bin/sh (its words are the caller's to quote) and waits for it.
CommandResult run_command(const std::string& command);

// The same with RLIMIT_FSIZE set to `max_file_bytes` and SIGXFSZ ignored in the child: any
// write past that size fails with EFBIG, as on a full disk but without needing one.
CommandResult run_command_with_file_size_limit(const std::string& command, std::size_t max_file_bytes);

// Starts argv (argv[0] as execvp finds it) without waiting, with its stdout written to
// `stdout_file` (created or truncated; empty: the test's own stdout). The child exits 126 when
// the file cannot be opened, 127 when the program cannot be run.
pid_t spawn_process(const std::vector<std::string>& argv, const std::string& stdout_file = "");

// Waits for a spawned process: its exit code, 128 + the signal that ended it, or -1.
int wait_exit(pid_t pid);

}  // namespace llrr::test
