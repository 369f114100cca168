#pragma once
// Running a built tool from a test: its exit code, stdout and stderr, captured separately.
#include <cstddef>
#include <string>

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

}  // namespace llrr::test
