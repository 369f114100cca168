// End-to-end proof of the SocketCAN bench harness: the kernel features the SocketCAN
// backend relies on (CAN_RAW, own-message echo, filters, error mask, receive timestamps)
// work on the vcan0 the harness sets up. Runs only where vcan exists (label vcan).
#include <gtest/gtest.h>

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <linux/sockios.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <optional>

namespace {

const char* vcan_name() {
  const char* env = std::getenv("LLRR_VCAN_IFACE");
  return env != nullptr && *env != '\0' ? env : "vcan0";
}

// Owns one CAN_RAW socket; closes it on scope exit so a failed assertion leaks nothing.
class RawSocket {
 public:
  RawSocket() : fd_(::socket(PF_CAN, SOCK_RAW, CAN_RAW)) {}
  RawSocket(const RawSocket&) = delete;
  RawSocket& operator=(const RawSocket&) = delete;
  ~RawSocket() {
    if (fd_ >= 0) {
      ::close(fd_);
    }
  }
  int fd() const { return fd_; }

  template <typename T>
  int set(int level, int option, const T& value) {
    return ::setsockopt(fd_, level, option, &value, sizeof(value));
  }

  int bind_to(unsigned int ifindex) {
    sockaddr_can addr{};
    addr.can_family = AF_CAN;
    addr.can_ifindex = static_cast<int>(ifindex);
    return ::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr));
  }

  bool send(const can_frame& frame) {
    return ::write(fd_, &frame, sizeof(frame)) == static_cast<ssize_t>(sizeof(frame));
  }

  // One frame, or nothing within timeout_ms. Reports recvmsg flags and the
  // SO_TIMESTAMPNS control message when the socket asked for one.
  struct Received {
    can_frame frame{};
    int msg_flags = 0;
    std::optional<timespec> stamp;
  };
  std::optional<Received> receive(int timeout_ms) {
    pollfd pfd{fd_, POLLIN, 0};
    if (::poll(&pfd, 1, timeout_ms) != 1) {
      return std::nullopt;
    }
    Received r;
    iovec iov{&r.frame, sizeof(r.frame)};
    alignas(cmsghdr) unsigned char control[CMSG_SPACE(sizeof(timespec))]{};
    msghdr msg{};
    msg.msg_iov = &iov;
    msg.msg_iovlen = 1;
    msg.msg_control = control;
    msg.msg_controllen = sizeof(control);
    if (::recvmsg(fd_, &msg, 0) != static_cast<ssize_t>(sizeof(r.frame))) {
      return std::nullopt;
    }
    r.msg_flags = msg.msg_flags;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMPNS) {
        timespec ts{};
        std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
        r.stamp = ts;
      }
    }
    return r;
  }

 private:
  int fd_;
};

std::int64_t to_ns(const timespec& ts) {
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

std::int64_t realtime_ns() {
  timespec ts{};
  ::clock_gettime(CLOCK_REALTIME, &ts);
  return to_ns(ts);
}

can_frame make_frame(canid_t id, std::uint8_t seed) {
  can_frame f{};
  f.can_id = id;
  f.len = 8;
  for (std::uint8_t i = 0; i < 8; ++i) {
    f.data[i] = static_cast<std::uint8_t>(seed + i);
  }
  return f;
}

void expect_same_frame(const can_frame& sent, const can_frame& got) {
  EXPECT_EQ(got.can_id, sent.can_id);
  ASSERT_EQ(got.len, sent.len);
  EXPECT_EQ(std::memcmp(got.data, sent.data, sent.len), 0);
}

class SocketCanSmoke : public ::testing::Test {
 protected:
  void SetUp() override {
    ifindex_ = ::if_nametoindex(vcan_name());
    ASSERT_NE(ifindex_, 0U) << "no CAN interface " << vcan_name()
                            << ": these tests run only via ctest -L vcan_vm (tests/vcan/README.md)";
  }
  unsigned int ifindex_ = 0;
};

constexpr int kTimeoutMs = 1000;

TEST_F(SocketCanSmoke, OwnMessageComesBackFlaggedAsConfirm) {
  RawSocket s;
  ASSERT_GE(s.fd(), 0) << std::strerror(errno);
  ASSERT_EQ(s.set(SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, 1), 0) << std::strerror(errno);
  ASSERT_EQ(s.bind_to(ifindex_), 0) << std::strerror(errno);

  const can_frame sent = make_frame(0x123, 0x10);
  ASSERT_TRUE(s.send(sent)) << std::strerror(errno);
  const auto got = s.receive(kTimeoutMs);
  ASSERT_TRUE(got.has_value()) << "own frame not echoed back";
  expect_same_frame(sent, got->frame);
  // MSG_CONFIRM is how the backend tells its own echo from another node's frame.
  EXPECT_NE(got->msg_flags & MSG_CONFIRM, 0);
}

TEST_F(SocketCanSmoke, SecondSocketReceivesWithKernelTimestamp) {
  RawSocket tx;
  RawSocket rx;
  ASSERT_GE(tx.fd(), 0);
  ASSERT_GE(rx.fd(), 0);
  ASSERT_EQ(rx.set(SOL_SOCKET, SO_TIMESTAMPNS, 1), 0) << std::strerror(errno);
  ASSERT_EQ(tx.bind_to(ifindex_), 0);
  ASSERT_EQ(rx.bind_to(ifindex_), 0);

  const can_frame sent = make_frame(0x1A5 | CAN_EFF_FLAG, 0x40);
  const std::int64_t before_ns = realtime_ns();
  ASSERT_TRUE(tx.send(sent)) << std::strerror(errno);
  const auto got = rx.receive(kTimeoutMs);
  const std::int64_t after_ns = realtime_ns();
  ASSERT_TRUE(got.has_value()) << "frame not received on a second socket";
  expect_same_frame(sent, got->frame);
  EXPECT_EQ(got->msg_flags & MSG_CONFIRM, 0) << "a foreign socket's frame is not a confirm";
  ASSERT_TRUE(got->stamp.has_value()) << "no SO_TIMESTAMPNS control message";
  EXPECT_GE(to_ns(*got->stamp), before_ns);
  EXPECT_LE(to_ns(*got->stamp), after_ns);
}

TEST_F(SocketCanSmoke, IoctlStampOfLastFrame) {
  RawSocket tx;
  RawSocket rx;
  ASSERT_EQ(tx.bind_to(ifindex_), 0);
  ASSERT_EQ(rx.bind_to(ifindex_), 0);
  timespec ts{};
  // The first query switches receive timestamping on; it has nothing to report yet.
  (void)::ioctl(rx.fd(), SIOCGSTAMPNS, &ts);

  const std::int64_t before_ns = realtime_ns();
  ASSERT_TRUE(tx.send(make_frame(0x321, 0x70)));
  ASSERT_TRUE(rx.receive(kTimeoutMs).has_value());
  const std::int64_t after_ns = realtime_ns();
  ASSERT_EQ(::ioctl(rx.fd(), SIOCGSTAMPNS, &ts), 0) << std::strerror(errno);
  EXPECT_GE(to_ns(ts), before_ns);
  EXPECT_LE(to_ns(ts), after_ns);
}

TEST_F(SocketCanSmoke, FilterDropsOtherIds) {
  RawSocket tx;
  RawSocket rx;
  const can_filter only{0x100, CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG};
  ASSERT_EQ(rx.set(SOL_CAN_RAW, CAN_RAW_FILTER, only), 0) << std::strerror(errno);
  ASSERT_EQ(tx.bind_to(ifindex_), 0);
  ASSERT_EQ(rx.bind_to(ifindex_), 0);

  ASSERT_TRUE(tx.send(make_frame(0x101, 1)));
  const can_frame wanted = make_frame(0x100, 2);
  ASSERT_TRUE(tx.send(wanted));
  const auto got = rx.receive(kTimeoutMs);
  ASSERT_TRUE(got.has_value());
  expect_same_frame(wanted, got->frame);
  EXPECT_FALSE(rx.receive(50).has_value()) << "filtered-out frame arrived";
}

TEST_F(SocketCanSmoke, ErrorFrameMaskIsAccepted) {
  RawSocket s;
  const can_err_mask_t wanted = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_BUSOFF | CAN_ERR_RESTARTED;
  ASSERT_EQ(s.set(SOL_CAN_RAW, CAN_RAW_ERR_FILTER, wanted), 0) << std::strerror(errno);
  can_err_mask_t read_back = 0;
  socklen_t len = sizeof(read_back);
  ASSERT_EQ(::getsockopt(s.fd(), SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &read_back, &len), 0)
      << std::strerror(errno);
  EXPECT_EQ(len, sizeof(read_back));
  EXPECT_EQ(read_back, wanted);
  ASSERT_EQ(s.bind_to(ifindex_), 0);
}

// No flow control on vcan: a burst must fit the socket buffer, which the harness enlarges.
TEST_F(SocketCanSmoke, BurstOfThousandFramesArrivesInOrder) {
  RawSocket tx;
  RawSocket rx;
  ASSERT_EQ(rx.set(SOL_SOCKET, SO_RCVBUF, 4 * 1024 * 1024), 0);
  ASSERT_EQ(tx.bind_to(ifindex_), 0);
  ASSERT_EQ(rx.bind_to(ifindex_), 0);
  constexpr int kFrames = 1000;
  for (int i = 0; i < kFrames; ++i) {
    can_frame f = make_frame(0x200, static_cast<std::uint8_t>(i));
    f.data[7] = static_cast<std::uint8_t>(i >> 8);
    // The vcan queue never blocks; ENOBUFS here would mean the tx side overflowed.
    ASSERT_TRUE(tx.send(f)) << "frame " << i << ": " << std::strerror(errno);
  }
  for (int i = 0; i < kFrames; ++i) {
    const auto got = rx.receive(kTimeoutMs);
    ASSERT_TRUE(got.has_value()) << "lost frame " << i;
    ASSERT_EQ(got->frame.data[0], static_cast<std::uint8_t>(i));
    ASSERT_EQ(got->frame.data[7], static_cast<std::uint8_t>(i >> 8));
  }
}

}  // namespace
