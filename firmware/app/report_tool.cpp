#include "firmware/app/report_tool.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

extern char** environ;

namespace llrr::firmware {

std::string run_report_tool(const std::string& dir) {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  const std::string tool = (ec ? std::filesystem::path(".") : self.parent_path()) / "llrr-report";
  if (::access(tool.c_str(), X_OK) != 0) {
    return "no plots: " + tool + " not found (build it, or run llrr-report " + dir + " later)";
  }
  std::string d = dir;
  char* argv[] = {const_cast<char*>(tool.c_str()), d.data(), nullptr};
  std::fflush(stdout);
  pid_t pid = -1;
  if (const int rc = ::posix_spawn(&pid, tool.c_str(), nullptr, nullptr, argv, environ); rc != 0) {
    return "no plots: cannot start " + tool + ": " + std::strerror(rc);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) return "no plots: " + tool + " " + dir + " failed";
  return "";
}

}  // namespace llrr::firmware
