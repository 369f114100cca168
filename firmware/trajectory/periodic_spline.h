#pragma once
// A periodic cubic spline through keyframes (phase in [0, 1), value): C2 everywhere, including
// across the wrap from phase 1 back to 0, so a gait cycle repeats without a jerk impulse.
// Derivatives are analytic (per unit phase).
#include <array>
#include <cstddef>
#include <span>

#include "firmware/trajectory/sample.h"

namespace llrr::firmware {

class PeriodicSpline {
 public:
  static constexpr std::size_t kMinKnots = 3;
  static constexpr std::size_t kMaxKnots = 32;

  PeriodicSpline() = default;  // constant zero
  // Build time. Throws std::invalid_argument unless kMinKnots <= n <= kMaxKnots, the sizes
  // match and the phases increase strictly within [0, 1).
  PeriodicSpline(std::span<const double> phase, std::span<const double> value);

  // Real-time. Any phase (wrapped into [0, 1)); vel and acc are d/dphase and d2/dphase2.
  Sample1 eval(double phase) const noexcept;

  std::size_t knots() const noexcept { return n_; }

 private:
  struct Piece {
    double x0 = 0.0;  // start phase
    double a = 0.0, b = 0.0, c = 0.0, d = 0.0;  // a + b dx + c dx^2 + d dx^3
  };
  // piece 0 is the wrap interval (last knot to first knot + 1), stored one period earlier so
  // that the pieces are sorted by start phase; pieces 1.. start at knots 0..n-2.
  std::array<Piece, kMaxKnots> piece_{};
  std::size_t n_ = 0;
  std::size_t pieces_ = 0;
};

}  // namespace llrr::firmware
