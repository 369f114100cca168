#pragma once
// Shared by the SocketCAN bench tests (label vcan): the interface, the bench board, the
// drive emulator in a thread, and a sniffer that records every frame with its kernel time.
#include <gtest/gtest.h>

#include <time.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <thread>
#include <vector>

#include "hal/socketcan/can_socket.h"
#include "hal/socketcan/socketcan_hardware.h"
#include "host_tools/drive_emu/emulator_config.h"
#include "host_tools/drive_emu/emulator_runner.h"
#include "tests/support/board_text.h"
#include "tests/support/timeout_scale.h"

namespace llrr::bench {

// CLOCK_REALTIME, the clock of the kernel's receive stamps.
inline hal::TimeNs realtime_now_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<hal::TimeNs>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

inline std::string vcan_iface() {
  const char* env = std::getenv("LLRR_VCAN_IFACE");
  return env != nullptr && *env != '\0' ? env : "vcan0";
}

inline const std::string kBenchBoard = LLRR_SOURCE_DIR "/boards/vcan-bench/board.yaml";

// In virtual time the controller has no wall-clock cadence (it may wait 20 ms for a silent
// drive), so the drives' wall-clock command timeout is set out of its way here; its own
// behaviour is covered frame by frame in socketcan_logic_test.
inline tools::EmulatorConfig bench_emulator_config() {
  tools::EmulatorConfig c = tools::emulator_config_from_board(kBenchBoard);
  c.command_timeout_ns = 2'000'000'000;
  return c;
}

// The homing tests' board (tests/closed_loop/homing/board.yaml: no joint sensors, incremental
// encoders from arbitrary power-up counts, commissioning, a homing: section, the world of the
// robot alone) with its plant moved behind the bench's SocketCAN bus: the emulated drives run
// that world, llrr-controller sees only the bus.
inline std::string homing_bench_board(const std::string& dir) {
  const std::string src = LLRR_SOURCE_DIR;
  const std::string homing = src + "/tests/closed_loop/homing/";
  std::string t = llrr::test::read_all(homing + "board.yaml");
  t = llrr::test::edited(t, "robot: ../../../boards/sim/robot.yaml", "robot: " + src + "/boards/sim/robot.yaml");
  t = llrr::test::edited(t, "    world: robot-alone.yaml", "    world: " + homing + "robot-alone.yaml");
  t = llrr::test::edited(t, "  type: plant\n  plant:",
                   "  type: socketcan\n  socketcan:\n    iface: " + vcan_iface() + "\n    can: " + src +
                       "/boards/vcan-bench/can.yaml\n    feedback_wait_ms: 200\n  plant:");
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/board.yaml";
  std::ofstream(path) << t;
  return path;
}

// The SocketCAN backend on the bench interface with the bench board's CAN map.
inline hal::SocketcanConfig bench_backend_config() {
  hal::SocketcanConfig c;
  c.iface = vcan_iface();
  c.can = hal::load_can_config(LLRR_SOURCE_DIR "/boards/vcan-bench/can.yaml");
  c.feedback_wait_ns = 20'000'000;
  c.start_timeout_ns = 1'000'000'000;
  return c;
}

// For tests that play the drives by hand after start_then_play_the_drives(): the emulator's
// heartbeats stop with it, so the heartbeat consumer (its own tests elsewhere) is off here.
inline hal::SocketcanConfig played_backend_config() {
  hal::SocketcanConfig c = bench_backend_config();
  c.can.heartbeat_consumer_ms = 0;
  return c;
}

// llrr-drive-emu's core on the bench interface, in a thread, for the lifetime of the object.
class EmulatorThread {
 public:
  explicit EmulatorThread(const tools::EmulatorConfig& config) : drives_(config) {
    tools::RunnerOptions o;
    o.iface = vcan_iface();
    o.stop = &stop_;
    o.ready = &ready_;
    thread_ = std::thread([this, o] {
      result_ = tools::run_emulator(drives_, o);
      done_.store(true);
    });
    // Ready once its socket is bound (the backend's start-up resets the drives, so their
    // first boot-up need not be seen); bounded, in case the socket cannot be opened.
    const auto until = std::chrono::steady_clock::now() + llrr::test::scaled(std::chrono::seconds(10));
    while (!ready_.load() && !done_.load() && std::chrono::steady_clock::now() < until) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
  }
  ~EmulatorThread() { stop(); }
  EmulatorThread(const EmulatorThread&) = delete;
  EmulatorThread& operator=(const EmulatorThread&) = delete;

  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  // Only after stop().
  const tools::EmulatedDrives& drives() const { return drives_; }
  const tools::RunnerResult& result() const { return result_; }

 private:
  tools::EmulatedDrives drives_;
  std::atomic<bool> stop_{false};
  std::atomic<bool> ready_{false};
  std::atomic<bool> done_{false};
  tools::RunnerResult result_;
  std::thread thread_;
};

// Every frame on the interface, with its kernel receive time, until stop().
class Sniffer {
 public:
  Sniffer() {
    ok_ = socket_.open(vcan_iface(), {}, 32 << 20);
    if (ok_) thread_ = std::thread([this] { loop(); });
  }
  ~Sniffer() { stop(); }
  void stop() {
    stop_.store(true);
    if (thread_.joinable()) thread_.join();
  }
  bool ok() const { return ok_; }
  const std::vector<hal::RawCanFrame>& frames() const { return frames_; }
  std::uint64_t overflows() const { return socket_.stats().rx_overflows; }

 private:
  void loop() {
    frames_.reserve(200'000);
    while (!stop_.load()) {
      socket_.wait_readable(10'000'000);
      hal::RawCanFrame f;
      while (socket_.receive(f) == hal::CanIo::kDone) frames_.push_back(f);
    }
  }
  hal::CanSocket socket_;
  bool ok_ = false;
  std::atomic<bool> stop_{false};
  std::vector<hal::RawCanFrame> frames_;
  std::thread thread_;
};

// Starts `hw` against the emulator and takes one read; then the emulator goes quiet (it stops
// with this function) and the test plays the drives by hand.
inline void start_then_play_the_drives(hal::SocketcanHardware& hw) {
  EmulatorThread emu(bench_emulator_config());
  ASSERT_TRUE(hw.start()) << hw.error();
  hal::Feedback fb;
  ASSERT_EQ(hw.read(0, fb), hal::IoStatus::kOk);
}

}  // namespace llrr::bench
