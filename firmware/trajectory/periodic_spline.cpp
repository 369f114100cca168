#include "firmware/trajectory/periodic_spline.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace llrr::firmware {

PeriodicSpline::PeriodicSpline(std::span<const double> phase, std::span<const double> value) {
  const std::size_t n = phase.size();
  if (n != value.size()) throw std::invalid_argument("periodic spline: phase and value lists differ in length");
  if (n < kMinKnots || n > kMaxKnots) {
    throw std::invalid_argument("periodic spline: needs " + std::to_string(kMinKnots) + " to " +
                                std::to_string(kMaxKnots) + " keyframes, got " + std::to_string(n));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!(phase[i] >= 0.0 && phase[i] < 1.0) || !std::isfinite(value[i])) {
      throw std::invalid_argument("periodic spline: keyframe " + std::to_string(i) + " outside phase [0, 1)");
    }
    if (i > 0 && !(phase[i] > phase[i - 1])) {
      throw std::invalid_argument("periodic spline: phases must increase strictly (keyframe " + std::to_string(i) +
                                  ")");
    }
  }
  // Interval i runs from knot i to knot i+1; the last one wraps to knot 0 one period later.
  auto h = [&](std::size_t i) { return i + 1 < n ? phase[i + 1] - phase[i] : phase[0] + 1.0 - phase[n - 1]; };
  auto y = [&](std::size_t i) { return value[i % n]; };
  // Cyclic tridiagonal system for the second derivatives M_i (small and built once: dense LU).
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(n));
  Eigen::VectorXd rhs(static_cast<Eigen::Index>(n));
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t im = (i + n - 1) % n;
    const std::size_t ip = (i + 1) % n;
    const auto ii = static_cast<Eigen::Index>(i);
    A(ii, static_cast<Eigen::Index>(im)) += h(im);
    A(ii, ii) += 2.0 * (h(im) + h(i));
    A(ii, static_cast<Eigen::Index>(ip)) += h(i);
    rhs(ii) = 6.0 * ((y(i + 1) - y(i)) / h(i) - (y(i) - y(i + n - 1)) / h(im));
  }
  const Eigen::VectorXd M = A.partialPivLu().solve(rhs);
  auto m = [&](std::size_t i) { return M(static_cast<Eigen::Index>(i % n)); };

  n_ = n;
  // A piece before knot 0 (from phase[n-1] - 1) lets eval() search only forward from 0.
  pieces_ = 0;
  auto add_piece = [&](double x0, std::size_t i) {
    const double hi = h(i);
    piece_[pieces_++] = {x0, y(i), (y(i + 1) - y(i)) / hi - hi * (2.0 * m(i) + m(i + 1)) / 6.0, 0.5 * m(i),
                         (m(i + 1) - m(i)) / (6.0 * hi)};
  };
  add_piece(phase[n - 1] - 1.0, n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) add_piece(phase[i], i);
}

Sample1 PeriodicSpline::eval(double phase) const noexcept {
  if (pieces_ == 0) return {};
  double x = phase - std::floor(phase);
  if (x >= 1.0) x = 0.0;  // rounding of a tiny negative phase
  // Past the last knot lies the wrap interval, which piece 0 describes one period earlier.
  if (x >= piece_[0].x0 + 1.0) x -= 1.0;
  std::size_t lo = 0;
  std::size_t hi = pieces_;
  while (hi - lo > 1) {  // last piece whose start is <= x
    const std::size_t mid = (lo + hi) / 2;
    if (piece_[mid].x0 <= x) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  const Piece& p = piece_[lo];
  const double dx = x - p.x0;
  return {p.a + dx * (p.b + dx * (p.c + dx * p.d)), p.b + dx * (2.0 * p.c + dx * 3.0 * p.d),
          2.0 * p.c + 6.0 * p.d * dx};
}

}  // namespace llrr::firmware
