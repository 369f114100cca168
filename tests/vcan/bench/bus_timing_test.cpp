// A 10 s firmware session on the bench (llrr-drive-emu's core in a thread, the loop flat out
// in virtual time): the drives' heartbeats stay on their 100 ms period whatever the command
// rate (counted and timed from the kernel stamps of a sniffer), and the bus load can-utils'
// canbusload reports over the session, next to llrr-canload's worst case for the same board.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <sstream>

#include "firmware/app/session.h"
#include "hal/can_protocol/bus_load.h"
#include "tests/support/run_command.h"
#include "tests/vcan/bench/bench_support.h"

namespace llrr {
namespace {

// canbusload's per-second lines for `iface`: " vcan0@1000000  frames  bits  payload  NN%".
std::vector<std::pair<std::uint64_t, double>> load_lines(const std::string& path, const std::string& iface) {
  std::vector<std::pair<std::uint64_t, double>> v;
  std::ifstream in(path);
  for (std::string l; std::getline(in, l);) {
    std::istringstream s(l);
    std::string name;
    std::uint64_t frames = 0, bits = 0, payload = 0;
    std::string pct;
    if (!(s >> name >> frames >> bits >> payload >> pct) || name.rfind(iface + "@", 0) != 0) continue;
    v.emplace_back(frames, std::stod(pct));
  }
  return v;
}

TEST(BusTiming, HeartbeatsKeepTheirPeriodAndTheLoadIsMeasured) {
  const hal::CanConfig can = hal::load_can_config(LLRR_SOURCE_DIR "/boards/vcan-bench/can.yaml");
  const std::string dir = LLRR_BIN_DIR "/../tests/vcan/bus-timing";
  ASSERT_EQ(std::system(("mkdir -p " + dir).c_str()), 0);
  const std::string iface = bench::vcan_iface();
  // canbusload's default estimate (worst-case stuffing) and its exact count (-e).
  const pid_t worst = test::spawn_process({"stdbuf", "-oL", "canbusload", iface + "@1000000"}, dir + "/canbusload.txt");
  const pid_t exact = test::spawn_process({"stdbuf", "-oL", "canbusload", "-e", iface + "@1000000"}, dir + "/canbusload-e.txt");
  ASSERT_GT(worst, 0);
  ASSERT_GT(exact, 0);
  bench::Sniffer sniff;
  ASSERT_TRUE(sniff.ok());
  bench::EmulatorThread emu(bench::bench_emulator_config());
  firmware::SessionOptions o;
  o.board_path = bench::kBenchBoard;
  o.exercise = "cpm-knee";
  o.duration_s = 10.0;
  o.plots = false;
  o.keep_telemetry = false;
  const auto t0 = std::chrono::steady_clock::now();
  const firmware::SessionResult r = firmware::run_session(o);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  emu.stop();
  sniff.stop();
  ::kill(worst, SIGINT);
  ::kill(exact, SIGINT);
  ::waitpid(worst, nullptr, 0);
  ::waitpid(exact, nullptr, 0);
  ASSERT_EQ(r.end, firmware::SessionEnd::kCompleted) << r.reason;

  // Heartbeats between NMT start and NMT stop, per drive, from the kernel stamps.
  hal::TimeNs start = 0, stop = 0;
  for (const hal::RawCanFrame& f : sniff.frames()) {
    if (f.error || f.id != hal::kNmtId || f.len != 2) continue;
    if (f.data[0] == 0x01 && start == 0) start = f.rx_time_ns;
    if (f.data[0] == 0x02) stop = f.rx_time_ns;
  }
  ASSERT_GT(stop, start);
  const double span_s = 1e-9 * static_cast<double>(stop - start);
  const double period_s = 1e-3 * can.heartbeat_period_ms;
  std::uint64_t commands = 0;
  for (const hal::RawCanFrame& f : sniff.frames()) {
    commands += !f.error && f.id == can.command_id && f.rx_time_ns > start && f.rx_time_ns < stop ? 1 : 0;
  }
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    std::vector<hal::TimeNs> t;
    for (const hal::RawCanFrame& f : sniff.frames()) {
      // Periodic ones: the state change to OPERATIONAL (at NMT start) is sent at once.
      if (!f.error && f.id == can.drives[j].heartbeat_id && f.rx_time_ns > start && f.rx_time_ns < stop &&
          f.data[0] == 0x05) {
        t.push_back(f.rx_time_ns);
      }
    }
    ASSERT_GE(t.size(), 2u);
    double max_gap_ms = 0.0;
    for (std::size_t i = 1; i < t.size(); ++i) max_gap_ms = std::max(max_gap_ms, 1e-6 * static_cast<double>(t[i] - t[i - 1]));
    // The producer restarts its period at each state change: one extra heartbeat at most.
    const double expected = span_s / period_s;
    EXPECT_NEAR(static_cast<double>(t.size()), expected + 1.0, 2.0) << hal::kJointNames[j];
    // A late one (the VM deschedules the emulator's thread) must never look like a dead
    // producer to the controller's heartbeat consumer.
    EXPECT_LT(max_gap_ms, can.heartbeat_consumer_ms) << hal::kJointNames[j];
    std::printf("MEASURED heartbeats %s: %zu in %.3f s between NMT start and stop (expected %.1f + 1 at %d ms), longest "
                "gap %.1f ms, with %llu commands (%.0f per s)\n",
                hal::kJointNames[j], t.size(), span_s, expected, can.heartbeat_period_ms, max_gap_ms,
                static_cast<unsigned long long>(commands), static_cast<double>(commands) / span_s);
  }

  // canbusload: seconds in which the session ran (a full second of commands), their load.
  const double rate_hz = static_cast<double>(commands) / span_s;
  const hal::BusLoad model = hal::worst_case_bus_load(can, rate_hz, 1e6);
  const hal::BusLoad model_1k = hal::worst_case_bus_load(can, 1000.0, 1e6);
  for (const auto& [file, what] : {std::pair<std::string, const char*>{"/canbusload.txt", "worst-case stuffing"},
                                   {"/canbusload-e.txt", "exact stuffing (-e)"}}) {
    const auto lines = load_lines(dir + file, iface);
    double max_pct = 0.0, sum = 0.0;
    int n = 0;
    for (const auto& [frames, pct] : lines) {
      if (frames < static_cast<std::uint64_t>(0.5 * rate_hz)) continue;  // start-up, shutdown, idle seconds
      max_pct = std::max(max_pct, pct);
      sum += pct;
      ++n;
    }
    ASSERT_GT(n, 3) << "canbusload reported no busy second in " << dir + file;
    // The model is the worst case (every frame fully stuffed, every EMCY the inhibit allows):
    // the bus as measured, on average over the session's seconds, stays below it at the
    // achieved command rate.
    EXPECT_LE(sum / n, model.load_percent) << what;
    std::printf("MEASURED canbusload %s: mean %.1f %%, max %.0f %% over %d busy s; llrr-canload worst case %.1f %% at the "
                "achieved %.0f Hz, %.1f %% at 1000 Hz (wall %.1f s)\n",
                what, sum / n, max_pct, n, model.load_percent, rate_hz, model_1k.load_percent, wall_s);
  }
}

}  // namespace
}  // namespace llrr
