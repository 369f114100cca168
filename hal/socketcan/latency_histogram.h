#pragma once
// Round-trip times in fixed 10 us bins up to 100 ms (plus one overflow bin): percentiles
// without storing samples. Real-time safe: no allocation after construction.
#include <array>
#include <cstdint>

#include "hal/types.h"

namespace llrr::hal {

class LatencyHistogram {
 public:
  static constexpr TimeNs kBinNs = 10'000;
  static constexpr std::size_t kBins = 10'000;  // 100 ms

  void add(TimeNs t_ns) noexcept {
    if (t_ns < 0) t_ns = 0;
    const auto b = static_cast<std::size_t>(t_ns / kBinNs);
    ++bins_[b < kBins ? b : kBins];
    ++count_;
    if (t_ns > max_ns_) max_ns_ = t_ns;
  }
  std::uint64_t count() const noexcept { return count_; }
  TimeNs max_ns() const noexcept { return max_ns_; }
  // Upper edge of the bin holding the q-quantile (q in [0, 1]); 0 when empty.
  TimeNs percentile_ns(double q) const noexcept {
    if (count_ == 0) return 0;
    const auto rank = static_cast<std::uint64_t>(q * static_cast<double>(count_ - 1)) + 1;
    std::uint64_t seen = 0;
    for (std::size_t b = 0; b <= kBins; ++b) {
      seen += bins_[b];
      if (seen >= rank) return b < kBins ? static_cast<TimeNs>(b + 1) * kBinNs : max_ns_;
    }
    return max_ns_;
  }
  void clear() noexcept {
    bins_.fill(0);
    count_ = 0;
    max_ns_ = 0;
  }

 private:
  std::array<std::uint32_t, kBins + 1> bins_{};
  std::uint64_t count_ = 0;
  TimeNs max_ns_ = 0;
};

}  // namespace llrr::hal
