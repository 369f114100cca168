#pragma once
// Explicit Cholesky solve of a symmetric positive definite 3x3 system, for the per-step
// path: no pivoting, no allocation, no branches beyond the arithmetic. The caller
// guarantees positive definiteness (an inertia matrix, possibly with rows of the identity).
#include <cmath>

#include "sim/dynamics/rigid_model.h"

namespace llrr::sim {

inline Vec3 solve_spd3(const Mat3& A, const Vec3& b) noexcept {
  const double l00 = std::sqrt(A(0, 0));
  const double l10 = A(1, 0) / l00;
  const double l20 = A(2, 0) / l00;
  const double l11 = std::sqrt(A(1, 1) - l10 * l10);
  const double l21 = (A(2, 1) - l20 * l10) / l11;
  const double l22 = std::sqrt(A(2, 2) - l20 * l20 - l21 * l21);
  // L y = b, then L^T x = y.
  const double y0 = b[0] / l00;
  const double y1 = (b[1] - l10 * y0) / l11;
  const double y2 = (b[2] - l20 * y0 - l21 * y1) / l22;
  Vec3 x;
  x[2] = y2 / l22;
  x[1] = (y1 - l21 * x[2]) / l11;
  x[0] = (y0 - l10 * x[1] - l20 * x[2]) / l00;
  return x;
}

}  // namespace llrr::sim
