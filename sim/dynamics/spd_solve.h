#pragma once
// Explicit LDL^T solve of a symmetric positive definite 3x3 system, for the per-step path:
// no pivoting, no allocation, no square roots, three divisions (the rest is multiplies, which
// matters at four solves per RK4 step). The caller guarantees positive definiteness (an
// inertia matrix, possibly with rows of the identity).
#include "sim/dynamics/rigid_model.h"

namespace llrr::sim {

inline Vec3 solve_spd3(const Mat3& A, const Vec3& b) noexcept {
  const double d0 = A(0, 0);
  const double id0 = 1.0 / d0;
  const double l10 = A(1, 0) * id0;
  const double l20 = A(2, 0) * id0;
  const double d1 = A(1, 1) - l10 * l10 * d0;
  const double id1 = 1.0 / d1;
  const double l21 = (A(2, 1) - l20 * l10 * d0) * id1;
  const double d2 = A(2, 2) - l20 * l20 * d0 - l21 * l21 * d1;
  const double id2 = 1.0 / d2;
  // L y = b, D z = y, L^T x = z.
  const double y0 = b[0];
  const double y1 = b[1] - l10 * y0;
  const double y2 = b[2] - l20 * y0 - l21 * y1;
  Vec3 x;
  x[2] = y2 * id2;
  x[1] = y1 * id1 - l21 * x[2];
  x[0] = y0 * id0 - l10 * x[1] - l20 * x[2];
  return x;
}

}  // namespace llrr::sim
