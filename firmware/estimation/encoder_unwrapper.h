#pragma once
// Extends the drive's wrapping int32 motor counts to an int64 count relative to the zero
// offset. Header-only, real-time safe.
#include <cstdint>

namespace llrr::firmware {

// The signed distance a - b on the int32 circle. Valid while the true motion between two
// samples is below 2^31 counts (~27 000 motor revolutions), i.e. always.
constexpr std::int32_t wrapped_difference(std::int32_t a, std::int32_t b) noexcept {
  // Unsigned subtraction is modular; the conversion back to int32 is modular since C++20.
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(a) - static_cast<std::uint32_t>(b));
}

class EncoderUnwrapper {
 public:
  // Real-time. Starts at the nearest representative of raw - zero on the int32 circle, so
  // an offset on the other side of the wrap point still gives a small angle.
  void reset(std::int32_t raw_counts, std::int32_t zero_offset_counts) noexcept {
    last_raw_ = raw_counts;
    counts_ = wrapped_difference(raw_counts, zero_offset_counts);
  }
  // Real-time: accumulates the wrapped step since the previous sample.
  std::int64_t update(std::int32_t raw_counts) noexcept {
    counts_ += wrapped_difference(raw_counts, last_raw_);
    last_raw_ = raw_counts;
    return counts_;
  }
  std::int64_t counts() const noexcept { return counts_; }

 private:
  std::int32_t last_raw_ = 0;
  std::int64_t counts_ = 0;
};

}  // namespace llrr::firmware
