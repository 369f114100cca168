#pragma once
// The missed start times of the last W cycles, for the overrun policy's sliding window
// (M missed of W cycles is a fault even when no run of them is long: a loop that misses one
// slot in ten is not keeping time). Fixed storage, O(1) per cycle, real-time safe.
#include <algorithm>
#include <array>
#include <cstdint>

namespace llrr::firmware {

class OverrunWindow {
 public:
  static constexpr int kMaxCycles = 4096;

  // Non-real-time. cycles in [1, kMaxCycles] (clamped).
  void configure(int cycles) noexcept {
    size_ = std::clamp(cycles, 1, kMaxCycles);
    reset();
  }
  void reset() noexcept {
    slots_.fill(0);
    next_ = 0;
    sum_ = 0;
  }
  // One cycle's missed start times (0 on time); returns the window's total with it.
  std::int64_t add(std::int64_t missed) noexcept {
    const auto m = static_cast<std::uint32_t>(std::clamp<std::int64_t>(missed, 0, UINT32_MAX));
    sum_ += static_cast<std::int64_t>(m) - static_cast<std::int64_t>(slots_[next_]);
    slots_[next_] = m;
    next_ = (next_ + 1) % static_cast<std::size_t>(size_);
    return sum_;
  }
  std::int64_t total() const noexcept { return sum_; }

 private:
  std::array<std::uint32_t, kMaxCycles> slots_{};
  int size_ = 1000;
  std::size_t next_ = 0;
  std::int64_t sum_ = 0;
};

}  // namespace llrr::firmware
