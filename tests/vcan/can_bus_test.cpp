// The SocketCAN backend on a bus that misbehaves, on vcan1 (vcan0 is the bench's): a TX path
// that really fills (a tbf qdisc with a tiny rate on the interface, and the small SO_SNDBUF),
// error frames by class through the real socket, and frames in formats the protocol never
// uses (29-bit, RTR, CAN FD) counted instead of filtered away. Root in the bench VM: it
// changes vcan1's qdisc and MTU and puts them back.
#include <gtest/gtest.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "hal/socketcan/socketcan_hardware.h"
#include "tests/vcan/bench/bench_support.h"

namespace llrr {
namespace {

constexpr const char* kIface = "vcan1";

hal::TimeNs mono_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<hal::TimeNs>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

hal::TimeNs cpu_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<hal::TimeNs>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

int sh(const std::string& cmd) {
  const std::string full = "PATH=/usr/sbin:/sbin:/usr/bin:/bin:$PATH " + cmd + " 2>&1";
  const int rc = std::system(full.c_str());
  return rc;
}

class CanBus : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // The bench helpers (emulator, backend config) follow LLRR_VCAN_IFACE.
    ::setenv("LLRR_VCAN_IFACE", kIface, 1);
    // CAN FD frames need an FD-sized MTU; vcan only changes it while down.
    ASSERT_EQ(sh(std::string("ip link set ") + kIface + " down && ip link set " + kIface + " mtu 72 && ip link set " +
                 kIface + " up"),
              0)
        << "cannot give " << kIface << " the CAN FD MTU (needs root: run in the bench VM)";
  }
  static void TearDownTestSuite() {
    (void)sh(std::string("tc qdisc del dev ") + kIface + " root");
    (void)sh(std::string("ip link set ") + kIface + " down && ip link set " + kIface + " mtu 16 && ip link set " +
             kIface + " up");
  }
  void TearDown() override { (void)sh(std::string("tc qdisc del dev ") + kIface + " root >/dev/null"); }

  static hal::SocketcanConfig config() {
    hal::SocketcanConfig c = bench::bench_backend_config();
    c.feedback_wait_ns = 2'000'000;
    return c;
  }
};

// Sends one classic or FD frame from a raw socket of its own (a foreign node on the bus).
class Node {
 public:
  Node() {
    fd_ = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
    const int on = 1;
    ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on));
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(::if_nametoindex(kIface));
    ok_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
  }
  ~Node() {
    if (fd_ >= 0) ::close(fd_);
  }
  bool ok() const { return ok_; }
  void send(canid_t id, std::uint8_t len, const std::uint8_t* data = nullptr) {
    can_frame f{};
    f.can_id = id;
    f.len = len;
    if (data != nullptr) std::memcpy(f.data, data, len);
    ASSERT_EQ(::write(fd_, &f, sizeof(f)), static_cast<ssize_t>(sizeof(f))) << std::strerror(errno);
  }
  void send_fd(canid_t id, std::uint8_t len) {
    canfd_frame f{};
    f.can_id = id;
    f.len = len;
    ASSERT_EQ(::write(fd_, &f, sizeof(f)), static_cast<ssize_t>(sizeof(f))) << std::strerror(errno);
  }
  void error(canid_t classes, std::uint8_t d1 = 0, std::uint8_t tec = 0, std::uint8_t rec = 0) {
    std::uint8_t d[8]{};
    d[1] = d1;
    d[6] = tec;
    d[7] = rec;
    send(CAN_ERR_FLAG | classes, CAN_ERR_DLC, d);
  }

 private:
  int fd_ = -1;
  bool ok_ = false;
};


// The TX path fills for real: tbf lets 1000 bytes/s through (62 frames/s) and queues at
// most 2 frames, so ENOBUFS comes from the qdisc; write() must come back at once every
// time, drop the frame and count it.
TEST_F(CanBus, FullTxQueueDropsTheCommandWithoutWaiting) {
  bench::EmulatorThread emu(bench::bench_emulator_config());
  hal::SocketcanHardware hw(config());
  ASSERT_TRUE(hw.start()) << hw.error();
  ASSERT_EQ(sh(std::string("tc qdisc add dev ") + kIface + " root tbf rate 8kbit burst 32 limit 32"), 0);
  constexpr int kCycles = 400;
  std::vector<hal::TimeNs> write_ns, write_cpu_ns;
  write_ns.reserve(kCycles);
  write_cpu_ns.reserve(kCycles);
  hal::Feedback fb;
  hal::Command cmd;
  int dropped = 0;
  for (int k = 0; k < kCycles; ++k) {
    const hal::TimeNs c0 = cpu_ns();
    const hal::TimeNs t0 = mono_ns();
    const hal::IoStatus st = hw.write(k * 1'000'000, (k + 1) * 1'000'000, cmd);
    write_ns.push_back(mono_ns() - t0);
    write_cpu_ns.push_back(cpu_ns() - c0);
    ASSERT_NE(st, hal::IoStatus::kError) << "a full queue is not a transport error";
    if (st == hal::IoStatus::kNoData) ++dropped;
    (void)hw.read((k + 1) * 1'000'000, fb);
    EXPECT_EQ(fb.link_faults & hal::link_fault::kTransport, 0) << k;
  }
  std::sort(write_ns.begin(), write_ns.end());
  std::sort(write_cpu_ns.begin(), write_cpu_ns.end());
  const double cpu_p99_us = 1e-3 * static_cast<double>(write_cpu_ns[write_cpu_ns.size() * 99 / 100]);
  const double cpu_max_us = 1e-3 * static_cast<double>(write_cpu_ns.back());
  const double p50_us = 1e-3 * static_cast<double>(write_ns[write_ns.size() / 2]);
  const double p99_us = 1e-3 * static_cast<double>(write_ns[write_ns.size() * 99 / 100]);
  const double max_us = 1e-3 * static_cast<double>(write_ns.back());
  const hal::CanSocketStats& ss = hw.socket_stats();
  std::printf("MEASURED tx-full: %d cycles, %d dropped (ENOBUFS %llu, EAGAIN %llu); write() wall us p50 %.1f p99 %.1f max %.1f, thread CPU us p99 %.1f max %.1f\n",
              kCycles, dropped, static_cast<unsigned long long>(ss.tx_queue_full),
              static_cast<unsigned long long>(ss.tx_sndbuf_full), p50_us, p99_us, max_us, cpu_p99_us, cpu_max_us);
  // 62 frames/s over well under 10 s of test: most of the 400 commands cannot have gone out.
  EXPECT_GT(dropped, kCycles / 2);
  EXPECT_EQ(hw.stats().tx_drops, static_cast<std::uint64_t>(dropped));
  EXPECT_EQ(ss.tx_would_block, static_cast<std::uint64_t>(dropped)) << "one attempt per command: no retries";
  EXPECT_EQ(hw.stats().tx_failures, 0u);
  // One non-blocking send per write (asserted above by the counts): a syscall, well inside a
  // 1 ms period. Under TCG single samples stretch to ms whatever the code does (the guest
  // charges host preemption of the vCPU to whichever thread ran), so the bound is held on
  // the 99th percentile of both wall and CPU time; the maxima are printed.
  EXPECT_LT(cpu_p99_us, 1000.0);
  EXPECT_LT(p99_us, 1000.0);
  hal::CanBusReport rep;
  ASSERT_TRUE(hw.can_report(rep));
  EXPECT_EQ(rep.tx_drops, static_cast<std::uint64_t>(dropped));
  EXPECT_EQ(rep.tx_retries, 0u);
  ASSERT_EQ(sh(std::string("tc qdisc del dev ") + kIface + " root"), 0);
  hw.stop();
}

// A slow qdisc with room for many frames: now the small SO_SNDBUF is what refuses (EAGAIN),
// after a handful of frames, instead of queueing commands that would go out seconds late.
TEST_F(CanBus, SmallSendBufferRefusesBeforeCommandsGoStale) {
  bench::EmulatorThread emu(bench::bench_emulator_config());
  hal::SocketcanHardware hw(config());
  ASSERT_TRUE(hw.start()) << hw.error();
  ASSERT_EQ(sh(std::string("tc qdisc add dev ") + kIface + " root tbf rate 8kbit burst 32 limit 100000"), 0);
  hal::Command cmd;
  int sent = 0;
  int dropped = 0;
  for (int k = 0; k < 200; ++k) {
    const hal::IoStatus st = hw.write(0, 1'000'000, cmd);
    ASSERT_NE(st, hal::IoStatus::kError);
    (st == hal::IoStatus::kOk ? sent : dropped) += 1;
  }
  const hal::CanSocketStats& ss = hw.socket_stats();
  std::printf("MEASURED sndbuf: %d accepted, %d refused (EAGAIN %llu, ENOBUFS %llu) with sndbuf_bytes %d\n", sent,
              dropped, static_cast<unsigned long long>(ss.tx_sndbuf_full),
              static_cast<unsigned long long>(ss.tx_queue_full), hw.config().sndbuf_bytes);
  EXPECT_GT(ss.tx_sndbuf_full, 0u);
  // At the qdisc's 62 frames/s, what the socket accepted waits at most this long.
  EXPECT_LT(sent, 40) << "the socket queued " << sent << " frames (" << sent / 62.0 << " s of this bus)";
  ASSERT_EQ(sh(std::string("tc qdisc del dev ") + kIface + " root"), 0);
  hw.stop();
}

TEST_F(CanBus, ErrorFramesFollowTheirClassRules) {
  hal::SocketcanHardware hw(config());
  ASSERT_NO_FATAL_FAILURE(bench::start_then_play_the_drives(hw));
  const hal::DriveProtocol p(hw.config().can);
  Node node;
  ASSERT_TRUE(node.ok());
  auto answer_all = [&] {
    for (std::size_t j = 0; j < hal::kJointCount; ++j) {
      hal::FeedbackMessage m;
      m.joint = static_cast<hal::Joint>(j);
      m.status = hal::status::kReady;
      m.sequence = hw.last_sequence();
      hal::CanFrame f;
      ASSERT_EQ(p.encode_feedback(m, f), hal::EncodeResult::kOk);
      node.send(f.id, f.len, f.data);
    }
  };
  hal::Feedback fb;
  auto cycle = [&](auto&& inject) {
    ASSERT_EQ(hw.write(0, 1'000'000, hal::Command{}), hal::IoStatus::kOk);
    answer_all();
    inject();
    hw.read(1'000'000, fb);
  };
  // Lost arbitration: normal on a shared bus, not even an advisory.
  cycle([&] { node.error(CAN_ERR_LOSTARB); });
  EXPECT_EQ(fb.link_errors, 0u);
  EXPECT_EQ(fb.link_faults, 0);
  EXPECT_EQ(hw.bus_errors().lost_arbitration, 1u);
  // Error-passive with counters: an advisory, and the bus state.
  cycle([&] { node.error(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_TX_PASSIVE, 130, 2); });
  EXPECT_EQ(fb.link_errors, 1u);
  EXPECT_EQ(fb.link_faults, 0);
  EXPECT_EQ(hw.bus_errors().state, hal::CanBusState::kPassive);
  EXPECT_EQ(hw.bus_errors().max_tec, 130);
  // Bus-off: a fault that lasts until the interface reports its restart.
  cycle([&] { node.error(CAN_ERR_BUSOFF); });
  EXPECT_EQ(fb.link_faults, hal::link_fault::kBusOff);
  cycle([] {});
  EXPECT_EQ(fb.link_faults, hal::link_fault::kBusOff) << "still bus-off in the next read";
  cycle([&] { node.error(CAN_ERR_RESTARTED); });
  EXPECT_EQ(fb.link_faults, 0);
  EXPECT_EQ(hw.bus_errors().state, hal::CanBusState::kActive);
  EXPECT_EQ(hw.bus_errors().worst, hal::CanBusState::kBusOff);
  EXPECT_EQ(hw.bus_errors().state_changes, 3u) << "passive, bus-off, active";
  // No-ACK while the drives answer: not "no drive on the bus".
  cycle([&] { node.error(CAN_ERR_ACK); });
  EXPECT_EQ(fb.link_faults, 0);
  // No-ACK and nobody answers: the fault at the feedback timeout, not before.
  const int n = hw.config().can.feedback_timeout_cycles;
  for (int k = 1; k <= n; ++k) {
    ASSERT_EQ(hw.write(0, 1'000'000, hal::Command{}), hal::IoStatus::kOk);
    node.error(CAN_ERR_ACK | CAN_ERR_BUSERROR);
    hw.read(1'000'000, fb);
    EXPECT_EQ((fb.link_faults & hal::link_fault::kNoAck) != 0, k == n) << "read " << k << " of " << n;
  }
  hal::CanBusReport rep;
  ASSERT_TRUE(hw.can_report(rep));
  EXPECT_EQ(rep.err_lost_arbitration, 1u);
  EXPECT_EQ(rep.err_passive, 1u);
  EXPECT_EQ(rep.err_bus_off, 1u);
  EXPECT_EQ(rep.err_restarted, 1u);
  EXPECT_EQ(rep.err_no_ack, static_cast<std::uint64_t>(1 + n));
  EXPECT_EQ(rep.error_frames, static_cast<std::uint64_t>(5 + n));
  hw.stop();
}

TEST_F(CanBus, ForeignFormatsAreReceivedAndCounted) {
  hal::SocketcanHardware hw(config());
  ASSERT_NO_FATAL_FAILURE(bench::start_then_play_the_drives(hw));
  Node node;
  ASSERT_TRUE(node.ok());
  const std::uint32_t fb_id = hw.config().can.drives[0].feedback_id;
  const auto before = hw.decode_stats().of(hal::DecodeResult::kUnsupported);
  ASSERT_EQ(hw.write(0, 1'000'000, hal::Command{}), hal::IoStatus::kOk);
  node.send(CAN_EFF_FLAG | 0x1234567u, 8);    // 29-bit, an id nobody uses
  node.send(CAN_EFF_FLAG | fb_id, 8);         // 29-bit with a feedback id's number
  node.send(CAN_RTR_FLAG | fb_id, 0);         // RTR on a feedback id
  node.send(CAN_RTR_FLAG | 0x555u, 0);        // RTR on an id nobody uses
  node.send_fd(fb_id, 8);                     // CAN FD on a feedback id
  node.send(0x555u, 8);                       // classic frame, unknown id: filtered, as before
  hal::Feedback fb;
  hw.read(1'000'000, fb);
  EXPECT_EQ(hw.decode_stats().of(hal::DecodeResult::kUnsupported) - before, 5u);
  hal::CanBusReport rep;
  ASSERT_TRUE(hw.can_report(rep));
  EXPECT_EQ(rep.rx_extended, 2u);
  EXPECT_EQ(rep.rx_remote, 2u);
  EXPECT_EQ(rep.rx_fd, 1u);
  EXPECT_EQ(fb.link_faults, 0) << "foreign frames are advisories";
  hw.stop();
}

}  // namespace
}  // namespace llrr
