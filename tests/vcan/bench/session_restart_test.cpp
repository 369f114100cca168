// A controller killed mid-session (SIGKILL: no stop(), no NMT stop) leaves the drives
// OPERATIONAL, and their command watchdog latches its timeout. The next session starts
// anyway, without restarting llrr-drive-emu: its start-up resets the drives' communication
// (NMT reset communication, PROTOCOL.md "Start-up"), which clears that latched timeout.
// llrr-drive-emu and the first llrr-firmware run as child processes; every wait is for
// something seen on the bus, bounded, never a fixed sleep.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <functional>
#include <mutex>
#include <thread>

#include "firmware/app/session.h"
#include "hal/can_protocol/emcy_codes.h"
#include "tests/support/run_command.h"
#include "tests/support/timeout_scale.h"
#include "tests/vcan/bench/bench_support.h"

namespace llrr {
namespace {

// Every data frame on the interface, readable while it records.
class BusWatch {
 public:
  BusWatch() {
    ok_ = socket_.open(bench::vcan_iface(), {}, 32 << 20);
    if (ok_) thread_ = std::thread([this] { loop(); });
  }
  ~BusWatch() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  bool ok() const { return ok_; }
  std::size_t size() const {
    std::lock_guard<std::mutex> l(m_);
    return frames_.size();
  }
  // Waits (bounded) until `done(frames from `from` on)` holds.
  bool wait_for(std::size_t from, const std::function<bool(const std::vector<hal::RawCanFrame>&, std::size_t)>& done,
                std::chrono::seconds bound) const {
    const auto until = std::chrono::steady_clock::now() + bound;
    while (std::chrono::steady_clock::now() < until) {
      {
        std::lock_guard<std::mutex> l(m_);
        if (done(frames_, from)) return true;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return false;
  }

 private:
  void loop() {
    while (!stop_.load()) {
      socket_.wait_readable(10'000'000);
      hal::RawCanFrame f;
      while (socket_.receive(f) == hal::CanIo::kDone) {
        std::lock_guard<std::mutex> l(m_);
        frames_.push_back(f);
      }
    }
  }
  hal::CanSocket socket_;
  bool ok_ = false;
  std::atomic<bool> stop_{false};
  mutable std::mutex m_;
  std::vector<hal::RawCanFrame> frames_;
  std::thread thread_;
};

bool is_heartbeat(const hal::RawCanFrame& f, std::uint32_t node, int state = -1) {
  return !f.error && f.id == 0x700 + node && f.len == 1 && (state < 0 || f.data[0] == state);
}

TEST(SessionRestart, AfterTheControllerIsKilledTheNextSessionStartsWithoutRestartingTheDrives) {
  BusWatch bus;
  ASSERT_TRUE(bus.ok());
  const pid_t emu = test::spawn_process({LLRR_BIN_DIR "/llrr-drive-emu", "--iface", bench::vcan_iface(), "--board",
                                        bench::kBenchBoard, "--command-timeout-ms", "100", "--quiet"},
                                       "/dev/null");
  ASSERT_GT(emu, 0);
  // Ready: a heartbeat from each drive.
  ASSERT_TRUE(bus.wait_for(0, [](const auto& v, std::size_t from) {
    bool seen[3]{};
    for (std::size_t i = from; i < v.size(); ++i) {
      for (std::uint32_t n = 1; n <= 3; ++n) seen[n - 1] = seen[n - 1] || is_heartbeat(v[i], n);
    }
    return seen[0] && seen[1] && seen[2];
  }, test::scaled(std::chrono::seconds(20)))) << "llrr-drive-emu never sent its heartbeats";

  const std::string dir = LLRR_BIN_DIR "/../tests/vcan/session-restart";
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  const pid_t first = test::spawn_process({LLRR_BIN_DIR "/llrr-firmware", "--board", bench::kBenchBoard, "--exercise",
                                          "cpm-knee", "--duration", "60", "--out", dir + "/killed"},
                                         "/dev/null");
  ASSERT_GT(first, 0);
  // Mid-run: 50 commands that enable every drive.
  const bool running = bus.wait_for(0, [](const auto& v, std::size_t from) {
    int enabled = 0;
    for (std::size_t i = from; i < v.size(); ++i) {
      enabled += !v[i].error && v[i].id == 0x200 && v[i].len == 8 && v[i].data[6] == 0x07 ? 1 : 0;
    }
    return enabled >= 50;
  }, test::scaled(std::chrono::seconds(120)));
  ::kill(first, SIGKILL);
  EXPECT_EQ(test::wait_exit(first), 128 + SIGKILL);
  ASSERT_TRUE(running) << "the first session never enabled the drives";
  const std::size_t killed_at = bus.size();

  // The drives' watchdog latches: EMCY 0x8250 (RPDO timeout) from each of them.
  ASSERT_TRUE(bus.wait_for(killed_at, [](const auto& v, std::size_t from) {
    bool seen[3]{};
    for (std::size_t i = from; i < v.size(); ++i) {
      const auto& f = v[i];
      if (f.error || f.id < 0x081 || f.id > 0x083 || f.len != 8) continue;
      const auto code = static_cast<std::uint16_t>(f.data[0] | (f.data[1] << 8));
      if (code == hal::emcy_code::kRpdoTimeout) seen[f.id - 0x081] = true;
    }
    return seen[0] && seen[1] && seen[2];
  }, test::scaled(std::chrono::seconds(20)))) << "the drives never announced their command timeout";
  const std::size_t latched_at = bus.size();

  firmware::SessionOptions o;
  o.board_path = bench::kBenchBoard;
  o.exercise = "cpm-knee";
  o.duration_s = 0.5;
  o.plots = false;
  o.keep_telemetry = false;
  const firmware::SessionResult r = firmware::run_session(o);
  EXPECT_EQ(r.end, firmware::SessionEnd::kCompleted) << r.reason;
  EXPECT_GT(r.cycles, 400u);

  // What it took on the bus: NMT reset communication to all, then a boot-up from each drive.
  EXPECT_TRUE(bus.wait_for(latched_at, [](const auto& v, std::size_t from) {
    std::size_t reset = v.size();
    for (std::size_t i = from; i < v.size() && reset == v.size(); ++i) {
      if (!v[i].error && v[i].id == 0x000 && v[i].len == 2 && v[i].data[0] == 0x82 && v[i].data[1] == 0) reset = i;
    }
    bool booted[3]{};
    for (std::size_t i = reset; i < v.size(); ++i) {
      for (std::uint32_t n = 1; n <= 3; ++n) booted[n - 1] = booted[n - 1] || is_heartbeat(v[i], n, 0x00);
    }
    return reset < v.size() && booted[0] && booted[1] && booted[2];
  }, test::scaled(std::chrono::seconds(10)))) << "no NMT reset communication followed by three boot-up messages";
  ::kill(emu, SIGTERM);
  EXPECT_EQ(test::wait_exit(emu), 0);
}

}  // namespace
}  // namespace llrr
