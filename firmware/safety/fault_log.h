#pragma once
// Fixed-capacity fault log: the supervisor records into it every cycle, so it never
// allocates. When full it keeps the oldest records (the first fault explains the others)
// and counts what it had to drop.
#include <array>
#include <cstddef>
#include <cstdint>

#include "firmware/safety/fault_codes.h"
#include "hal/types.h"

namespace llrr::firmware {

struct FaultRecord;  // supervisor.h

template <typename Record, std::size_t Capacity>
class FixedLog {
 public:
  static constexpr std::size_t kCapacity = Capacity;

  // Real-time. False (and counted) when the log is full.
  bool push(const Record& r) noexcept {
    if (count_ == Capacity) {
      ++dropped_;
      return false;
    }
    records_[count_++] = r;
    return true;
  }
  void clear() noexcept {
    count_ = 0;
    dropped_ = 0;
  }
  const Record* data() const noexcept { return records_.data(); }
  std::size_t size() const noexcept { return count_; }
  std::uint32_t dropped() const noexcept { return dropped_; }
  const Record& operator[](std::size_t i) const noexcept { return records_[i]; }

 private:
  std::array<Record, Capacity> records_{};
  std::size_t count_ = 0;
  std::uint32_t dropped_ = 0;
};

}  // namespace llrr::firmware
