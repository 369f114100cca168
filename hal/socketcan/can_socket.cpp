#include "hal/socketcan/can_socket.h"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <vector>

namespace llrr::hal {

CanSocket::~CanSocket() { close(); }

void CanSocket::close() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

CanErrorInfo classify_error_frame(const can_frame& f) noexcept {
  CanErrorInfo e;
  const canid_t c = f.can_id & CAN_ERR_MASK;
  e.bus_off = (c & CAN_ERR_BUSOFF) != 0;
  e.no_ack = (c & CAN_ERR_ACK) != 0;
  e.lost_arbitration = (c & CAN_ERR_LOSTARB) != 0;
  e.restarted = (c & CAN_ERR_RESTARTED) != 0;
  e.protocol = (c & CAN_ERR_PROT) != 0;
  e.transceiver = (c & CAN_ERR_TRX) != 0;
  e.tx_timeout = (c & CAN_ERR_TX_TIMEOUT) != 0;
  if ((c & CAN_ERR_CRTL) != 0) {
    const std::uint8_t d1 = f.len > 1 ? f.data[1] : 0;
    e.warning = (d1 & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) != 0;
    e.passive = (d1 & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) != 0;
    e.back_to_active = (d1 & CAN_ERR_CRTL_ACTIVE) != 0;
    e.controller_other = !e.warning && !e.passive && !e.back_to_active;
  }
  const canid_t classes = CAN_ERR_BUSOFF | CAN_ERR_ACK | CAN_ERR_LOSTARB | CAN_ERR_RESTARTED | CAN_ERR_PROT |
                          CAN_ERR_TRX | CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL;
  e.bus_error_only = (c & CAN_ERR_BUSERROR) != 0 && (c & classes) == 0;
  if ((c & CAN_ERR_CNT) != 0 && f.len >= 8) {
    e.has_counters = true;
    e.tx_error_count = f.data[6];
    e.rx_error_count = f.data[7];
  }
  return e;
}

bool CanSocket::open(const std::string& iface, std::span<const std::uint32_t> rx_ids, int rcvbuf_bytes) {
  CanSocketOptions o;
  o.rcvbuf_bytes = rcvbuf_bytes;
  return open(iface, rx_ids, o);
}

bool CanSocket::open(const std::string& iface, std::span<const std::uint32_t> rx_ids, const CanSocketOptions& options) {
  const int rcvbuf_bytes = options.rcvbuf_bytes;
  close();
  last_drop_count_ = 0;
  auto fail = [this, &iface](const std::string& what) {
    error_ = "CAN interface '" + iface + "': " + what + ": " + std::strerror(errno);
    close();
    return false;
  };
  if (iface.empty() || iface.size() >= IFNAMSIZ) {
    error_ = "CAN interface name '" + iface + "' is empty or too long";
    return false;
  }
  fd_ = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd_ < 0) return fail("socket(PF_CAN, SOCK_RAW, CAN_RAW) failed (kernel without CAN support?)");

  std::vector<can_filter> filters;
  filters.reserve(rx_ids.size() + 2);
  // Foreign formats: the id filter ignores RTR (so an RTR on our ids passes) and two more
  // filters pass every 29-bit and every RTR frame, for the caller to count and reject.
  const canid_t id_mask = options.accept_foreign_formats ? (CAN_SFF_MASK | CAN_EFF_FLAG)
                                                         : (CAN_SFF_MASK | CAN_EFF_FLAG | CAN_RTR_FLAG);
  for (std::uint32_t id : rx_ids) filters.push_back(can_filter{id & CAN_SFF_MASK, id_mask});
  if (options.accept_foreign_formats && !rx_ids.empty()) {
    filters.push_back(can_filter{CAN_EFF_FLAG, CAN_EFF_FLAG});
    filters.push_back(can_filter{CAN_RTR_FLAG, CAN_RTR_FLAG});
  }
  if (!filters.empty() &&
      ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, filters.data(),
                   static_cast<socklen_t>(filters.size() * sizeof(can_filter))) < 0) {
    return fail("setting receive filters failed");
  }
  const can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_LOSTARB | CAN_ERR_CRTL | CAN_ERR_PROT |
                                  CAN_ERR_TRX | CAN_ERR_ACK | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR |
                                  CAN_ERR_RESTARTED;
  if (::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) < 0) {
    return fail("enabling error frames failed");
  }
  if (::setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &rcvbuf_bytes, sizeof(rcvbuf_bytes)) < 0) {
    return fail("setting SO_RCVBUF failed");
  }
  if (options.sndbuf_bytes > 0 &&
      ::setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &options.sndbuf_bytes, sizeof(options.sndbuf_bytes)) < 0) {
    return fail("setting SO_SNDBUF failed");
  }
  const int on = 1;
  // FD frames reach only sockets that asked for them: without this they would vanish
  // uncounted. Sending stays classic (a 16-byte write on an FD socket is a CAN 2.0 frame).
  if (options.accept_foreign_formats && ::setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof(on)) < 0) {
    return fail("enabling CAN FD frames (CAN_RAW_FD_FRAMES) failed");
  }
  if (::setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof(on)) < 0) {
    return fail("enabling SO_TIMESTAMPNS failed");
  }
  if (::setsockopt(fd_, SOL_SOCKET, SO_RXQ_OVFL, &on, sizeof(on)) < 0) {
    return fail("enabling SO_RXQ_OVFL failed");
  }
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, iface.c_str(), iface.size() + 1);
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) return fail("no such interface");
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) < 0) return fail("bind failed");
  error_.clear();
  return true;
}

CanIo CanSocket::send(const RawCanFrame& frame) noexcept {
  if (fd_ < 0) {
    ++stats_.tx_errors;
    return CanIo::kError;
  }
  can_frame f{};
  f.can_id = frame.extended ? ((frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG) : (frame.id & CAN_SFF_MASK);
  if (frame.remote) f.can_id |= CAN_RTR_FLAG;
  // An error frame (class bits in the id): only a test bench sends one, standing in for what
  // a CAN controller reports to its host (vcan passes it to every other socket).
  if (frame.error) f.can_id = (frame.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  f.len = frame.len > 8 ? 8 : frame.len;
  std::memcpy(f.data, frame.data, f.len);
  const ssize_t n = ::send(fd_, &f, sizeof(f), MSG_DONTWAIT);
  if (n == static_cast<ssize_t>(sizeof(f))) {
    ++stats_.tx_frames;
    return CanIo::kDone;
  }
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS)) {
    ++stats_.tx_would_block;
    ++(errno == ENOBUFS ? stats_.tx_queue_full : stats_.tx_sndbuf_full);
    return CanIo::kWouldBlock;
  }
  ++stats_.tx_errors;
  return CanIo::kError;
}

CanIo CanSocket::receive(RawCanFrame& frame) noexcept {
  if (fd_ < 0) return CanIo::kError;
  canfd_frame f{};
  iovec iov{&f, sizeof(f)};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof(control);
  const ssize_t n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
  if (n < 0) {
    if (errno == EAGAIN || errno == EWOULDBLOCK) return CanIo::kWouldBlock;
    ++stats_.rx_errors;
    return CanIo::kError;
  }
  const bool is_fd = n == static_cast<ssize_t>(CANFD_MTU);
  if ((n != static_cast<ssize_t>(CAN_MTU) && !is_fd) || (msg.msg_flags & (MSG_TRUNC | MSG_CTRUNC)) != 0) {
    ++stats_.rx_errors;
    return CanIo::kError;
  }
  frame = RawCanFrame{};
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
      frame.rx_time_ns = static_cast<TimeNs>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t drops = 0;
      std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
      // The kernel reports a running uint32 total; unsigned difference survives its wrap.
      stats_.rx_overflows += static_cast<std::uint32_t>(drops - last_drop_count_);
      last_drop_count_ = drops;
    }
  }
  frame.error = (f.can_id & CAN_ERR_FLAG) != 0;
  frame.extended = (f.can_id & CAN_EFF_FLAG) != 0;
  frame.remote = (f.can_id & CAN_RTR_FLAG) != 0;
  frame.id = frame.error ? (f.can_id & CAN_ERR_MASK) : frame.extended ? (f.can_id & CAN_EFF_MASK) : (f.can_id & CAN_SFF_MASK);
  frame.fd = is_fd;
  frame.len = f.len > 8 ? 8 : f.len;
  std::memcpy(frame.data, f.data, frame.len);
  ++stats_.rx_frames;
  if (is_fd) ++stats_.rx_fd;
  if (frame.error) {
    ++stats_.error_frames;
    can_frame c{};
    c.can_id = f.can_id;
    c.len = frame.len;
    std::memcpy(c.data, f.data, frame.len);
    frame.err = classify_error_frame(c);
  }
  return CanIo::kDone;
}

namespace {
// One bounded ppoll; EINTR just ends the wait early (callers loop on their own deadline).
bool wait_for(int fd, short events, TimeNs timeout_ns) noexcept {
  if (fd < 0) return false;
  if (timeout_ns < 0) timeout_ns = 0;
  pollfd p{fd, events, 0};
  const timespec ts{static_cast<time_t>(timeout_ns / 1'000'000'000), static_cast<long>(timeout_ns % 1'000'000'000)};
  const int r = ::ppoll(&p, 1, &ts, nullptr);
  return r > 0 && (p.revents & events) != 0;
}
}  // namespace

bool CanSocket::wait_readable(TimeNs timeout_ns) noexcept { return wait_for(fd_, POLLIN, timeout_ns); }

bool CanSocket::wait_writable(TimeNs timeout_ns) noexcept { return wait_for(fd_, POLLOUT, timeout_ns); }

}  // namespace llrr::hal
