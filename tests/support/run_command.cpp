#include "tests/support/run_command.h"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace llrr::test {

CommandResult run_command(const std::string& command) {
  static std::atomic<int> counter{0};
  // stderr goes to a file: popen gives one pipe, and the two streams must stay apart.
  const auto err_path = std::filesystem::temp_directory_path() /
                        ("llrr_test_stderr_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
  CommandResult r;
  FILE* pipe = ::popen((command + " 2>" + err_path.string()).c_str(), "r");
  if (pipe == nullptr) return r;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, pipe)) > 0;) r.out.append(buf, n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err_path);
  std::stringstream s;
  s << e.rdbuf();
  r.err = s.str();
  std::filesystem::remove(err_path);
  return r;
}

}  // namespace llrr::test
