#pragma once
// Finds the continuous peaks of a smooth plan between its grid samples. Validation samples the
// first copy of a repeating plan for all of them, but the exhaustive walk sampled every copy,
// each at other phases (a copy need not last a whole number of sample periods): it could see
// a point of the copy that lies between the first copy's samples. So for the first copy every
// discrete local maximum of each watched quantity (per joint: q, -q, |qd|, |qdd|) is refined
// by golden-section search over its bracket of two sample periods to the peak itself, which
// is at least any sample of any copy near it. Not real-time.
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "firmware/trajectory/sample.h"

namespace llrr::firmware {

inline constexpr std::size_t kWatchedQuantities = 12;
using Watched = std::array<double, kWatchedQuantities>;

inline Watched watched_of(const Sample3& m) noexcept {
  Watched w{};
  for (std::size_t j = 0; j < 3; ++j) {
    w[4 * j] = m.pos[j];
    w[4 * j + 1] = -m.pos[j];
    w[4 * j + 2] = std::abs(m.vel[j]);
    w[4 * j + 3] = std::abs(m.acc[j]);
  }
  return w;
}

inline Watched max_of(const Watched& a, const Watched& b) noexcept {
  Watched w{};
  for (std::size_t q = 0; q < kWatchedQuantities; ++q) w[q] = std::max(a[q], b[q]);
  return w;
}

class PeakRefiner {
 public:
  static constexpr int kIterations = 40;  // a 2 ms bracket shrinks below 1e-10 s

  void reset() noexcept { have_ = 0; }

  // One grid sample (in time order) of watched values v at t. eval(t) gives the values anywhere;
  // on_peak(t) is called with each refined peak's time. Returns the evaluations spent.
  template <typename Eval, typename OnPeak>
  std::uint64_t feed(double t, const Watched& v, Eval&& eval, OnPeak&& on_peak) {
    std::uint64_t spent = 0;
    if (have_ == 2) {
      for (std::size_t q = 0; q < kWatchedQuantities; ++q) {
        const double a = v_[0][q], b = v_[1][q], c = v[q];
        // Strictly above one neighbour (a plateau is its own peak, already sampled).
        const double eps = 1e-12 * (1.0 + std::abs(b));
        if (b >= a && b >= c && (b > a + eps || b > c + eps) && std::isfinite(b)) {
          on_peak(golden(t_[0], t, q, eval, spent));
        }
      }
    }
    if (have_ == 2) {
      t_[0] = t_[1];
      v_[0] = v_[1];
      t_[1] = t;
      v_[1] = v;
    } else {
      t_[have_] = t;
      v_[have_] = v;
      ++have_;
    }
    return spent;
  }

 private:
  template <typename Eval>
  static double golden(double lo, double hi, std::size_t q, Eval& eval, std::uint64_t& spent) {
    constexpr double kInvPhi = 0.6180339887498949;
    double x1 = hi - kInvPhi * (hi - lo), x2 = lo + kInvPhi * (hi - lo);
    double f1 = eval(x1)[q], f2 = eval(x2)[q];
    spent += 2;
    for (int i = 0; i < kIterations; ++i) {
      if (f1 < f2) {
        lo = x1;
        x1 = x2;
        f1 = f2;
        x2 = lo + kInvPhi * (hi - lo);
        f2 = eval(x2)[q];
      } else {
        hi = x2;
        x2 = x1;
        f2 = f1;
        x1 = hi - kInvPhi * (hi - lo);
        f1 = eval(x1)[q];
      }
      ++spent;
    }
    return f1 < f2 ? x2 : x1;
  }

  std::array<double, 2> t_{};
  std::array<Watched, 2> v_{};
  int have_ = 0;
};

}  // namespace llrr::firmware
