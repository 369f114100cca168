#pragma once
// RawCanFrame (the socket's view) <-> CanFrame (the codec's view). Real-time safe.
#include <cstring>

#include "hal/can_protocol/can_frame.h"
#include "hal/socketcan/can_socket.h"

namespace llrr::hal {

inline CanFrame to_can_frame(const RawCanFrame& r) noexcept {
  CanFrame f;
  f.id = r.id;
  // The socket never reports more than 8; a longer DLC would be malformed for the codec anyway.
  f.len = r.len > kCanMaxLen ? kCanMaxLen : r.len;
  std::memcpy(f.data, r.data, f.len);
  f.extended = r.extended;
  f.remote = r.remote;
  f.error = r.error;
  f.fd = r.fd;
  return f;
}

inline RawCanFrame to_raw_frame(const CanFrame& f) noexcept {
  RawCanFrame r;
  r.id = f.id;
  r.len = f.len > kCanMaxLen ? kCanMaxLen : f.len;
  std::memcpy(r.data, f.data, r.len);
  r.extended = f.extended;
  r.remote = f.remote;
  r.error = f.error;
  r.fd = f.fd;
  return r;
}

}  // namespace llrr::hal
