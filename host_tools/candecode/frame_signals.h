#pragma once
// The signals of a decoded frame under their DBC names, in physical units: what
// llrr-candecode prints. Names must match boards/*/llrr.dbc (tests/can checks it).
#include <array>
#include <cstddef>
#include <cstdint>

#include "hal/can_protocol/messages.h"

namespace llrr::tools {

struct Signal {
  const char* name = "";
  double value = 0.0;
  const char* unit = "";
  bool integral = true;  // print as an integer (counts, bits, codes)
};

struct SignalList {
  std::array<Signal, 20> items{};
  std::size_t count = 0;
  void add(const char* name, double value, const char* unit = "", bool integral = true) noexcept {
    if (count < items.size()) items[count++] = Signal{name, value, unit, integral};
  }
};

SignalList signals_of(const hal::DecodedFrame& f) noexcept;

// Error frame (CAN_ERR_FLAG): the error classes of `class_bits` and the details in `data`,
// each as a 0/1 signal (counters as numbers). `frame_name` is "ERROR_FRAME".
SignalList error_frame_signals(std::uint32_t class_bits, const std::uint8_t* data, std::uint8_t len) noexcept;
inline constexpr const char* kErrorFrameName = "ERROR_FRAME";

}  // namespace llrr::tools
