#pragma once
// Cycle-time statistics without allocation: a fixed histogram of 1 us bins up to 20 ms, plus
// an overflow bin and the exact maximum. Percentiles are bin upper edges (so within 1 us).
#include <array>
#include <cstdint>

#include "hal/types.h"

namespace llrr::firmware {

class DurationHistogram {
 public:
  static constexpr std::int64_t kBinNs = 1'000;
  static constexpr std::size_t kBins = 20'000;

  // Real-time safe.
  void add(hal::TimeNs d) noexcept;
  void clear() noexcept;
  std::uint64_t count() const noexcept { return count_; }
  hal::TimeNs max() const noexcept { return max_; }
  // Smallest bin upper edge below which at least fraction p of the samples lie; the exact
  // max when p lands in the overflow bin. 0 when empty.
  hal::TimeNs percentile(double p) const noexcept;
  // Samples below d (d rounded down to a bin edge; everything when d is past the last bin).
  std::uint64_t count_below(hal::TimeNs d) const noexcept;

 private:
  std::array<std::uint32_t, kBins> bins_{};
  std::uint64_t overflow_ = 0;
  std::uint64_t count_ = 0;
  hal::TimeNs max_ = 0;
};

struct CycleStats {
  DurationHistogram period;   // wake-to-wake
  DurationHistogram compute;  // wake to the end of the cycle's work
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  int consecutive_overruns = 0;      // missed start times in a row (a stall through k counts k)
  int max_consecutive_overruns = 0;
  std::uint64_t missed_slots = 0;    // start times missed in all (overruns and late wakes)
  std::int64_t max_missed_in_window = 0;  // the overrun window's peak
  std::uint64_t dt_clamped = 0;      // cycles whose measured period was clamped to [T/2, 2T]
};

}  // namespace llrr::firmware
