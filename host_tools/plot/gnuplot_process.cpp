#include "host_tools/plot/gnuplot_process.h"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

#include "host_tools/plot/plot.h"

extern char** environ;

namespace llrr::tools::plot {
namespace {

// Closes a file descriptor on scope exit so every error path stays leak-free.
struct Fd {
  int fd = -1;
  ~Fd() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

ProcessResult run_gnuplot(const std::string& executable, const std::string& script_path) {
  int pipe_fds[2];
  if (::pipe(pipe_fds) != 0) throw PlotError(std::string("cannot create a pipe for gnuplot: ") + std::strerror(errno));
  Fd read_end{pipe_fds[0]};
  Fd write_end{pipe_fds[1]};

  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", 0, 0);  // never wait for input
  posix_spawn_file_actions_adddup2(&actions, write_end.fd, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, write_end.fd, STDERR_FILENO);
  posix_spawn_file_actions_addclose(&actions, read_end.fd);

  std::vector<char> exe(executable.begin(), executable.end());
  exe.push_back('\0');
  std::vector<char> script(script_path.begin(), script_path.end());
  script.push_back('\0');
  char* argv[] = {exe.data(), script.data(), nullptr};

  pid_t pid = -1;
  const int rc = ::posix_spawnp(&pid, exe.data(), &actions, nullptr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    std::string msg = "cannot run '" + executable + "': " + std::strerror(rc);
    if (rc == ENOENT) msg += " (is gnuplot installed? e.g. apt-get install gnuplot-nox)";
    throw PlotError(msg);
  }
  ::close(write_end.fd);
  write_end.fd = -1;

  ProcessResult result;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(read_end.fd, buf, sizeof buf);
    if (n > 0) {
      result.output.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw PlotError(std::string("waiting for gnuplot failed: ") + std::strerror(errno));
  }
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return result;
}

}  // namespace llrr::tools::plot
