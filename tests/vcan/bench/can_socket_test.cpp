// hal::CanSocket and the codec on a real SocketCAN stack (vcan): send/receive, filters,
// kernel timestamps, error frames, RX overflow counting, and encode -> socket -> decode.
#include <gtest/gtest.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <net/if.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <array>
#include <cstring>

#include "hal/can_protocol/drive_protocol.h"
#include "hal/socketcan/frame_convert.h"
#include "tests/vcan/bench/bench_support.h"

namespace llrr {
namespace {

using hal::CanIo;
using hal::CanSocket;
using hal::RawCanFrame;

hal::TimeNs realtime_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<hal::TimeNs>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

bool receive_within(CanSocket& s, RawCanFrame& f, hal::TimeNs timeout_ns = 1'000'000'000) {
  if (s.receive(f) == CanIo::kDone) return true;
  return s.wait_readable(timeout_ns) && s.receive(f) == CanIo::kDone;
}

RawCanFrame frame(std::uint32_t id, std::uint8_t seed, std::uint8_t len = 8) {
  RawCanFrame f;
  f.id = id;
  f.len = len;
  for (std::uint8_t i = 0; i < len; ++i) f.data[i] = static_cast<std::uint8_t>(seed + i);
  return f;
}

TEST(CanSocket, OpenFailsClearlyOnMissingInterface) {
  CanSocket s;
  EXPECT_FALSE(s.open("nosuchcan9", {}));
  EXPECT_NE(std::string(s.error()).find("nosuchcan9"), std::string::npos) << s.error();
  EXPECT_FALSE(s.is_open());
}

TEST(CanSocket, SendReceiveWithKernelTimestamp) {
  CanSocket tx, rx;
  ASSERT_TRUE(tx.open(bench::vcan_iface(), {})) << tx.error();
  const std::array<std::uint32_t, 1> ids{0x5A1};
  ASSERT_TRUE(rx.open(bench::vcan_iface(), ids)) << rx.error();
  const RawCanFrame sent = frame(0x5A1, 0x30, 5);
  const hal::TimeNs before = realtime_ns();
  ASSERT_EQ(tx.send(sent), CanIo::kDone);
  RawCanFrame got;
  ASSERT_TRUE(receive_within(rx, got));
  const hal::TimeNs after = realtime_ns();
  EXPECT_EQ(got.id, 0x5A1u);
  ASSERT_EQ(got.len, 5);
  EXPECT_EQ(std::memcmp(got.data, sent.data, 5), 0);
  EXPECT_FALSE(got.error || got.extended || got.remote);
  EXPECT_GE(got.rx_time_ns, before);
  EXPECT_LE(got.rx_time_ns, after);
  EXPECT_EQ(tx.stats().tx_frames, 1u);
  EXPECT_EQ(rx.stats().rx_frames, 1u);
}

TEST(CanSocket, FiltersPassOnlyTheGivenIds) {
  CanSocket tx, rx;
  ASSERT_TRUE(tx.open(bench::vcan_iface(), {}));
  const std::array<std::uint32_t, 2> ids{0x5B1, 0x5B3};
  ASSERT_TRUE(rx.open(bench::vcan_iface(), ids));
  for (std::uint32_t id : {0x5B0u, 0x5B1u, 0x5B2u, 0x5B3u}) ASSERT_EQ(tx.send(frame(id, 1)), CanIo::kDone);
  RawCanFrame ext = frame(0x5B1, 2);
  ext.extended = true;  // same number, 29-bit: not ours
  ASSERT_EQ(tx.send(ext), CanIo::kDone);
  RawCanFrame got;
  ASSERT_TRUE(receive_within(rx, got));
  EXPECT_EQ(got.id, 0x5B1u);
  ASSERT_TRUE(receive_within(rx, got));
  EXPECT_EQ(got.id, 0x5B3u);
  EXPECT_FALSE(receive_within(rx, got, 100'000'000)) << "got id 0x" << std::hex << got.id;
}

TEST(CanSocket, ErrorFramesPassTheErrorMaskDespiteFilters) {
  CanSocket rx;
  const std::array<std::uint32_t, 1> ids{0x5C1};
  ASSERT_TRUE(rx.open(bench::vcan_iface(), ids));
  // A controller would raise these; on vcan a raw socket can inject them.
  const int fd = ::socket(PF_CAN, SOCK_RAW, CAN_RAW);
  ASSERT_GE(fd, 0);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = static_cast<int>(::if_nametoindex(bench::vcan_iface().c_str()));
  ASSERT_EQ(::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
  can_frame e{};
  e.can_id = CAN_ERR_FLAG | CAN_ERR_BUSOFF;
  e.len = CAN_ERR_DLC;
  ASSERT_EQ(::write(fd, &e, sizeof(e)), static_cast<ssize_t>(sizeof(e)));
  can_frame masked{};
  masked.can_id = CAN_ERR_FLAG | CAN_ERR_BUSERROR;  // enabled too
  masked.len = CAN_ERR_DLC;
  ASSERT_EQ(::write(fd, &masked, sizeof(masked)), static_cast<ssize_t>(sizeof(masked)));
  ::close(fd);
  RawCanFrame got;
  ASSERT_TRUE(receive_within(rx, got));
  EXPECT_TRUE(got.error);
  EXPECT_EQ(got.id, static_cast<std::uint32_t>(CAN_ERR_BUSOFF));
  ASSERT_TRUE(receive_within(rx, got));
  EXPECT_EQ(got.id, static_cast<std::uint32_t>(CAN_ERR_BUSERROR));
  EXPECT_EQ(rx.stats().error_frames, 2u);
}

TEST(CanSocket, KernelDropsAreCountedFromRxqOverflow) {
  CanSocket tx, rx;
  ASSERT_TRUE(tx.open(bench::vcan_iface(), {}));
  const std::array<std::uint32_t, 1> ids{0x5D1};
  // An explicit SO_RCVBUF overrides the VM's large rmem_default; the kernel doubles 4096 and
  // keeps at least its minimum: room for about ten frames (each skb costs ~1 KiB of truesize).
  ASSERT_TRUE(rx.open(bench::vcan_iface(), ids, 4096));
  // Flood without reading. vcan loops each frame back inside send(), so the receive queue
  // is full long before the last one.
  constexpr int kSent = 400;
  for (int i = 0; i < kSent; ++i) ASSERT_EQ(tx.send(frame(0x5D1, static_cast<std::uint8_t>(i))), CanIo::kDone) << i;
  RawCanFrame got;
  std::uint64_t received = 0;
  while (rx.receive(got) == CanIo::kDone) ++received;
  ASSERT_GT(received, 0u);
  ASSERT_LT(received, static_cast<std::uint64_t>(kSent)) << "the 8 KiB buffer should have overflowed";
  // The kernel stamps its drop total on the frames it queues AFTER the drops; the frames
  // drained above were all queued before them. One more frame, into the now empty queue,
  // carries the full count.
  const RawCanFrame marker = frame(0x5D1, 0xA5, 3);
  ASSERT_EQ(tx.send(marker), CanIo::kDone);
  ASSERT_TRUE(receive_within(rx, got));
  EXPECT_EQ(got.len, 3);
  EXPECT_EQ(got.data[0], 0xA5);
  EXPECT_EQ(rx.stats().rx_overflows, static_cast<std::uint64_t>(kSent) - received)
      << "every frame sent and not received was counted as a kernel drop (received " << received << ")";
  EXPECT_EQ(rx.stats().rx_frames, received + 1);
}

TEST(CanSocket, WaitReadableIsBounded) {
  CanSocket rx;
  const std::array<std::uint32_t, 1> ids{0x5E1};
  ASSERT_TRUE(rx.open(bench::vcan_iface(), ids));
  timespec a{}, b{};
  ::clock_gettime(CLOCK_MONOTONIC, &a);
  EXPECT_FALSE(rx.wait_readable(30'000'000));
  ::clock_gettime(CLOCK_MONOTONIC, &b);
  const double waited_ms = static_cast<double>(b.tv_sec - a.tv_sec) * 1e3 + static_cast<double>(b.tv_nsec - a.tv_nsec) * 1e-6;
  EXPECT_GE(waited_ms, 29.0);
  EXPECT_TRUE(rx.wait_writable(0)) << "an idle vcan TX queue has room";
}

// Every frame kind of the protocol survives the trip through a real socket unchanged.
TEST(CodecOverSocket, EveryFrameKindRoundTrips) {
  const hal::CanConfig cfg = hal::load_can_config(LLRR_SOURCE_DIR "/boards/vcan-bench/can.yaml");
  const hal::DriveProtocol p(cfg);
  CanSocket tx, rx;
  ASSERT_TRUE(tx.open(bench::vcan_iface(), {}));
  ASSERT_TRUE(rx.open(bench::vcan_iface(), {}));
  auto trip = [&](const hal::CanFrame& f) {
    EXPECT_EQ(tx.send(hal::to_raw_frame(f)), CanIo::kDone);
    RawCanFrame got;
    EXPECT_TRUE(receive_within(rx, got));
    hal::DecodedFrame d;
    EXPECT_EQ(p.decode(hal::to_can_frame(got), d), hal::DecodeResult::kOk);
    return d;
  };
  hal::CanFrame f;
  hal::Command cmd;
  cmd.joints[0] = {0.5f, true};
  cmd.joints[2] = {-0.25f, false};
  ASSERT_EQ(p.encode_command(cmd, 201, f), hal::EncodeResult::kOk);
  hal::DecodedFrame d = trip(f);
  EXPECT_EQ(d.command.sequence, 201);
  EXPECT_NEAR(d.command.command.joints[0].duty, 0.5f, 1.0 / 32767);
  EXPECT_TRUE(d.command.command.joints[0].enable);
  EXPECT_NEAR(d.command.command.joints[2].duty, -0.25f, 1.0 / 32767);
  EXPECT_FALSE(d.command.command.joints[2].enable);

  hal::FeedbackMessage fm;
  fm.joint = hal::Joint::kKnee;
  fm.encoder_counts = -123456;
  fm.current_A = -3.25f;
  fm.status = hal::status::kReady | hal::status::kEnabled;
  fm.sequence = 201;
  ASSERT_EQ(p.encode_feedback(fm, f), hal::EncodeResult::kOk);
  d = trip(f);
  EXPECT_EQ(d.type.joint, hal::Joint::kKnee);
  EXPECT_EQ(d.feedback.encoder_counts, -123456);
  EXPECT_FLOAT_EQ(d.feedback.current_A, -3.25f);
  EXPECT_EQ(d.feedback.status, fm.status);
  EXPECT_EQ(d.feedback.sequence, 201);

  hal::EmcyMessage em;
  em.joint = hal::Joint::kAnkle;
  em.faults = hal::drive_fault::kEncoder;
  em.error_code = 0x7305;
  em.error_register = 0x81;
  ASSERT_EQ(p.encode_emcy(em, f), hal::EncodeResult::kOk);
  d = trip(f);
  EXPECT_EQ(d.emcy.joint, hal::Joint::kAnkle);
  EXPECT_EQ(d.emcy.faults, hal::drive_fault::kEncoder);

  ASSERT_EQ(p.encode_heartbeat({hal::Joint::kHip, hal::NmtState::kOperational}, f), hal::EncodeResult::kOk);
  d = trip(f);
  EXPECT_EQ(d.heartbeat.state, hal::NmtState::kOperational);

  ASSERT_EQ(p.encode_nmt({hal::NmtCommand::kStart, 0}, f), hal::EncodeResult::kOk);
  d = trip(f);
  EXPECT_EQ(d.nmt.command, hal::NmtCommand::kStart);
}

}  // namespace
}  // namespace llrr
