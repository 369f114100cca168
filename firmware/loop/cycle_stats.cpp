#include "firmware/loop/cycle_stats.h"

#include <cmath>

namespace llrr::firmware {

void DurationHistogram::add(hal::TimeNs d) noexcept {
  if (d < 0) d = 0;
  const auto bin = static_cast<std::size_t>(d / kBinNs);
  if (bin < kBins) {
    ++bins_[bin];
  } else {
    ++overflow_;
  }
  ++count_;
  if (d > max_) max_ = d;
}

void DurationHistogram::clear() noexcept {
  bins_.fill(0);
  overflow_ = 0;
  count_ = 0;
  max_ = 0;
}

hal::TimeNs DurationHistogram::percentile(double p) const noexcept {
  if (count_ == 0) return 0;
  const auto need = static_cast<std::uint64_t>(std::ceil(p * static_cast<double>(count_)));
  std::uint64_t seen = 0;
  for (std::size_t b = 0; b < kBins; ++b) {
    seen += bins_[b];
    if (seen >= need && seen > 0) {
      const hal::TimeNs edge = static_cast<hal::TimeNs>(b + 1) * kBinNs;
      return edge < max_ ? edge : max_;
    }
  }
  return max_;
}

std::uint64_t DurationHistogram::count_below(hal::TimeNs d) const noexcept {
  if (d <= 0) return 0;
  const auto end = static_cast<std::size_t>(d / kBinNs);
  if (end >= kBins) return count_;
  std::uint64_t n = 0;
  for (std::size_t b = 0; b < end; ++b) n += bins_[b];
  return n;
}

}  // namespace llrr::firmware
