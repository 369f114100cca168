#include "host_tools/faultcampaign/process_pool.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace llrr::tools::faultcampaign {
namespace {

using Clock = std::chrono::steady_clock;

struct Running {
  pid_t pid = -1;
  std::size_t index = 0;
  Clock::time_point started;
  bool killed = false;
};

pid_t spawn(const Job& job) {
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, job.log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
  std::vector<char*> args;
  for (const std::string& a : job.argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  const int rc = posix_spawn(&pid, args[0], &fa, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&fa);
  if (rc != 0) throw std::runtime_error("cannot start " + job.argv[0] + ": " + std::strerror(rc));
  return pid;
}

}  // namespace

void run_jobs(std::size_t count, int jobs, double timeout_s, const std::function<Job(std::size_t)>& next,
              const std::function<void(std::size_t, const ProcessEnd&)>& done) {
  std::vector<Running> running;
  std::size_t started = 0;
  const auto timeout = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(timeout_s));
  while (started < count || !running.empty()) {
    while (started < count && running.size() < static_cast<std::size_t>(jobs)) {
      running.push_back({spawn(next(started)), started, Clock::now(), false});
      ++started;
    }
    bool reaped = false;
    for (auto it = running.begin(); it != running.end();) {
      int status = 0;
      const pid_t r = ::waitpid(it->pid, &status, WNOHANG);
      if (r == 0) {
        if (!it->killed && Clock::now() - it->started > timeout) {
          ::kill(it->pid, SIGKILL);
          it->killed = true;
        }
        ++it;
        continue;
      }
      if (r < 0 && errno == EINTR) continue;
      ProcessEnd end;
      end.wall_s = std::chrono::duration<double>(Clock::now() - it->started).count();
      if (it->killed) {
        end.timed_out = true;
      } else if (r > 0 && WIFSIGNALED(status)) {
        end.signal = WTERMSIG(status);
      } else if (r > 0 && WIFEXITED(status)) {
        end.exit_code = WEXITSTATUS(status);
      }
      const std::size_t index = it->index;
      it = running.erase(it);
      reaped = true;
      done(index, end);
    }
    if (!reaped) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace llrr::tools::faultcampaign
