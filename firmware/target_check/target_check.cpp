#include "firmware/target_check/target_check.h"

#include <libsocketcan.h>
#include <linux/can/netlink.h>
#include <net/if_arp.h>
#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <sys/resource.h>
#include <sys/utsname.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>

#include "hal/can_protocol/bus_load.h"
#include "hal/socketcan/socketcan_config.h"

namespace llrr::firmware {
namespace {

std::optional<std::string> read_line(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line)) return std::nullopt;
  return line;
}

std::optional<long> read_long(const std::string& path) {
  const auto line = read_line(path);
  if (!line) return std::nullopt;
  try {
    return std::stol(*line);
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// Whether `cpu` is in a sysfs CPU list such as "1-3,5".
bool in_cpu_list(const std::string& list, int cpu) {
  std::stringstream ss(list);
  std::string part;
  while (std::getline(ss, part, ',')) {
    if (part.empty()) continue;
    const auto dash = part.find('-');
    try {
      const int lo = std::stoi(part.substr(0, dash));
      const int hi = dash == std::string::npos ? lo : std::stoi(part.substr(dash + 1));
      if (cpu >= lo && cpu <= hi) return true;
    } catch (const std::exception&) {
      return false;
    }
  }
  return false;
}

std::string limit_text(rlim_t v) { return v == RLIM_INFINITY ? "unlimited" : std::to_string(v); }

// Asks for SCHED_FIFO on the calling thread and puts the old policy back at once: the
// only true answer to "would the loop thread get it" (a capability, an RLIMIT_RTPRIO, or a
// cgroup's real-time budget may each grant or refuse it).
void try_fifo(int priority, TargetFacts& f) {
  rlimit rl{};
  getrlimit(RLIMIT_RTPRIO, &rl);
  int old_policy = 0;
  sched_param old_param{};
  pthread_getschedparam(pthread_self(), &old_policy, &old_param);
  sched_param want{};
  want.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &want);
  if (rc == 0) {
    pthread_setschedparam(pthread_self(), old_policy, &old_param);
    f.fifo_granted = true;
    f.fifo_detail = "SCHED_FIFO " + std::to_string(priority) + " granted (RLIMIT_RTPRIO " +
                    limit_text(rl.rlim_cur) + ")";
  } else {
    f.fifo_detail = "SCHED_FIFO " + std::to_string(priority) + " refused: " + std::strerror(rc) +
                    " (RLIMIT_RTPRIO " + limit_text(rl.rlim_cur) +
                    "); grant CAP_SYS_NICE or LimitRTPRIO (the systemd unit does)";
  }
}

void try_memlock(TargetFacts& f) {
  rlimit rl{};
  getrlimit(RLIMIT_MEMLOCK, &rl);
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    munlockall();
    f.memlock_granted = true;
    f.memlock_detail = "mlockall granted (RLIMIT_MEMLOCK " + limit_text(rl.rlim_cur) + ")";
  } else {
    f.memlock_detail = std::string("mlockall refused: ") + std::strerror(errno) + " (RLIMIT_MEMLOCK " +
                       limit_text(rl.rlim_cur) + "); grant CAP_IPC_LOCK or LimitMEMLOCK=infinity";
  }
}

const char* can_state_name(int s) {
  switch (s) {
    case CAN_STATE_ERROR_ACTIVE: return "error-active";
    case CAN_STATE_ERROR_WARNING: return "error-warning";
    case CAN_STATE_ERROR_PASSIVE: return "error-passive";
    case CAN_STATE_BUS_OFF: return "bus-off";
    case CAN_STATE_STOPPED: return "stopped";
    case CAN_STATE_SLEEPING: return "sleeping";
    default: return "unknown";
  }
}

}  // namespace

int tx_queue_max_frames(std::int64_t bitrate_bps, int command_timeout_ms) noexcept {
  if (bitrate_bps <= 0 || command_timeout_ms <= 0) return 0;
  const double frame_s = hal::worst_case_frame_bits(8) / static_cast<double>(bitrate_bps);
  return static_cast<int>(1e-3 * command_timeout_ms / frame_s);
}

TargetRequirements target_requirements(const BoardConfig& board) {
  TargetRequirements w;
  w.fifo_priority = board.loop.fifo_priority;
  w.loop_cpu = board.loop.cpu;
  if (board.backend.socketcan) {
    // The section was kept unread by the board loader; the backend's own visitor checks it
    // (and throws a ConfigError naming file and key, as a session would).
    sim::yaml::ConfigReader section = *board.backend.socketcan;
    const hal::SocketcanConfig sc = hal::load_socketcan_config(section, board.loop.rate_hz);
    w.iface = sc.iface;
    w.bitrate_bps = sc.can.bitrate_bps;
    w.command_timeout_ms = sc.can.command_timeout_ms;
  }
  w.tx_queue_max = tx_queue_max_frames(w.bitrate_bps, w.command_timeout_ms);
  return w;
}

TargetFacts read_target_facts(const std::string& iface, int fifo_priority, int loop_cpu) {
  TargetFacts f;
  f.iface = iface;
  const std::string net = "/sys/class/net/" + iface;
  if (const auto type = read_long(net + "/type")) {
    f.iface_exists = true;
    f.iface_is_can = *type == ARPHRD_CAN;
    if (const auto flags = read_line(net + "/flags")) {
      try {
        f.iface_up = (std::stoul(*flags, nullptr, 16) & 0x1u) != 0;  // IFF_UP
      } catch (const std::exception&) {
      }
    }
    if (const auto q = read_long(net + "/tx_queue_len")) f.tx_queue_len = static_cast<int>(*q);
  }
  if (f.iface_is_can) {
    can_bittiming bt{};
    if (can_get_bittiming(iface.c_str(), &bt) == 0 && bt.bitrate != 0) f.bitrate_bps = bt.bitrate;
    int state = 0;
    if (can_get_state(iface.c_str(), &state) == 0) f.can_state = state;
    __u32 restart = 0;
    if (can_get_restart_ms(iface.c_str(), &restart) == 0) f.restart_ms = restart;
    can_ctrlmode cm{};
    if (can_get_ctrlmode(iface.c_str(), &cm) == 0) f.berr_reporting = (cm.flags & CAN_CTRLMODE_BERR_REPORTING) != 0;
  }
  try_fifo(fifo_priority, f);
  try_memlock(f);
  f.loop_cpu = loop_cpu;
  if (loop_cpu >= 0) {
    const std::string cpu = "/sys/devices/system/cpu/cpu" + std::to_string(loop_cpu);
    const auto online = read_line("/sys/devices/system/cpu/online");
    f.loop_cpu_online = online && in_cpu_list(*online, loop_cpu);
    f.governor = read_line(cpu + "/cpufreq/scaling_governor");
    if (const auto isolated = read_line("/sys/devices/system/cpu/isolated")) {
      f.cpu_isolated = in_cpu_list(*isolated, loop_cpu);
    }
  }
  f.preempt_rt = read_long("/sys/kernel/realtime").value_or(0) == 1;
  utsname u{};
  if (uname(&u) == 0) f.kernel = std::string(u.release) + " " + u.version;
  return f;
}

TargetCheckReport judge_target(const TargetRequirements& w, const TargetFacts& f, const TargetCheckOptions& o) {
  TargetCheckReport r;
  auto add = [&r](CheckStatus s, std::string item, std::string detail) {
    r.lines.push_back({s, std::move(item), std::move(detail)});
  };
  const auto pass_if = [](bool ok) { return ok ? CheckStatus::kPass : CheckStatus::kFail; };
  const std::string& i = w.iface;

  if (!f.iface_exists) {
    add(CheckStatus::kFail, i + " present",
        "no interface '" + i + "' (is the CAN controller's driver loaded? `ip link show " + i + "`)");
  } else if (!f.iface_is_can) {
    add(CheckStatus::kFail, i + " present", "'" + i + "' is not a CAN interface");
  } else {
    add(CheckStatus::kPass, i + " present", "a CAN interface");
    add(pass_if(f.iface_up), i + " up",
        f.iface_up ? "administratively up" : "down: `ip link set " + i + " up` (the .network file does it)");
    if (!f.bitrate_bps) {
      add(CheckStatus::kFail, i + " bitrate",
          "no bit timing (a virtual interface, or not configured); want " + std::to_string(w.bitrate_bps));
    } else {
      add(pass_if(static_cast<std::int64_t>(*f.bitrate_bps) == w.bitrate_bps), i + " bitrate",
          std::to_string(*f.bitrate_bps) + " bit/s, can.yaml says " + std::to_string(w.bitrate_bps));
    }
    if (!f.can_state) {
      add(CheckStatus::kFail, i + " error state", "the driver does not report one");
    } else {
      add(pass_if(*f.can_state == CAN_STATE_ERROR_ACTIVE), i + " error state",
          std::string(can_state_name(*f.can_state)) + ", want error-active");
    }
    // The bus-off policy (hal/socketcan/README.md): manual restart, or an automatic one
    // slower than the drives' watchdog, so a restart always finds the drives braked.
    if (!f.restart_ms) {
      add(CheckStatus::kFail, i + " restart-ms", "the driver does not report it");
    } else {
      const bool ok = *f.restart_ms == 0 || static_cast<int>(*f.restart_ms) > w.command_timeout_ms;
      add(pass_if(ok), i + " restart-ms",
          std::to_string(*f.restart_ms) + " ms; want 0 (manual) or more than the " +
              std::to_string(w.command_timeout_ms) + " ms command timeout");
    }
    if (!f.berr_reporting) {
      add(CheckStatus::kFail, i + " berr-reporting", "the driver does not report its control mode");
    } else {
      add(pass_if(*f.berr_reporting), i + " berr-reporting",
          *f.berr_reporting ? "on (no-ACK is reported by name)" : "off: no-ACK shows only as error-passive");
    }
  }
  if (f.tx_queue_len) {
    const bool ok = *f.tx_queue_len >= w.tx_queue_min && *f.tx_queue_len <= w.tx_queue_max;
    add(pass_if(ok), i + " txqueuelen",
        std::to_string(*f.tx_queue_len) + " frames; want " + std::to_string(w.tx_queue_min) + ".." +
            std::to_string(w.tx_queue_max) + " (a full queue must drain within the command timeout)");
  }
  add(pass_if(f.fifo_granted), "real-time priority", f.fifo_detail);
  add(pass_if(f.memlock_granted), "memory locking", f.memlock_detail);
  if (f.loop_cpu >= 0) {
    add(pass_if(f.loop_cpu_online), "loop CPU " + std::to_string(f.loop_cpu),
        f.loop_cpu_online ? "online" : "not online: change loop.cpu in the board file");
    if (!f.governor) {
      add(CheckStatus::kInfo, "CPU governor", "no cpufreq on CPU " + std::to_string(f.loop_cpu) + " (clock not scaled)");
    } else {
      add(pass_if(*f.governor == "performance"), "CPU governor",
          *f.governor + " on CPU " + std::to_string(f.loop_cpu) + ", want performance");
    }
    if (f.cpu_isolated) {
      add(CheckStatus::kInfo, "CPU isolation",
          *f.cpu_isolated ? "CPU " + std::to_string(f.loop_cpu) + " is isolated (isolcpus)"
                          : "CPU " + std::to_string(f.loop_cpu) + " is shared with other tasks (isolcpus not set)");
    }
  }
  add(f.preempt_rt ? CheckStatus::kPass : (o.require_preempt_rt ? CheckStatus::kFail : CheckStatus::kInfo), "PREEMPT_RT",
      (f.preempt_rt ? "yes: " : "no (a 1 kHz loop needs a PREEMPT_RT kernel): ") + f.kernel);
  return r;
}

int TargetCheckReport::failed() const noexcept {
  int n = 0;
  for (const auto& l : lines) n += l.status == CheckStatus::kFail ? 1 : 0;
  return n;
}

const char* check_status_name(CheckStatus s) noexcept {
  switch (s) {
    case CheckStatus::kPass: return "PASS";
    case CheckStatus::kFail: return "FAIL";
    case CheckStatus::kInfo: return "INFO";
  }
  return "?";
}

TargetCheckReport run_target_check(const BoardConfig& board, const TargetCheckOptions& options) {
  if (board.backend.type != "socketcan") {
    TargetCheckReport r;
    r.lines.push_back({CheckStatus::kFail, "backend",
                       board.file + ": backend.type is '" + board.backend.type +
                           "'; the check is for a board on a CAN bus (backend.type: socketcan)"});
    return r;
  }
  const TargetRequirements wanted = target_requirements(board);
  return judge_target(wanted, read_target_facts(wanted.iface, wanted.fifo_priority, wanted.loop_cpu), options);
}

std::string format_report(const TargetCheckReport& report) {
  std::string out;
  int passed = 0;
  for (const auto& l : report.lines) {
    out += check_status_name(l.status);
    out += "  " + l.item + ": " + l.detail + "\n";
    passed += l.status == CheckStatus::kPass ? 1 : 0;
  }
  out += "check: " + std::to_string(passed) + " passed, " + std::to_string(report.failed()) + " failed\n";
  return out;
}

}  // namespace llrr::firmware
