#pragma once
// Running a built tool from a test: its exit code, stdout and stderr, captured separately.
#include <string>

namespace llrr::test {

struct CommandResult {
  int exit_code = -1;  // -1 when the command could not be run or did not exit normally
  std::string out;     // stdout
  std::string err;     // stderr
};

// Runs `command` through /bin/sh (its words are the caller's to quote) and waits for it.
CommandResult run_command(const std::string& command);

}  // namespace llrr::test
