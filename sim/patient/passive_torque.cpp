#include "sim/patient/passive_torque.h"

#include <cmath>

namespace llrr::sim {
namespace {

const double kCutoffValue = std::exp(-kPassiveCutoffWidths);
const double kCapValue = std::exp(kPassiveCapWidths);

// e(a) of the header: a = how many widths the joint is beyond the edge (negative inside).
inline double edge_term(double a) noexcept {
  if (a <= -kPassiveCutoffWidths) return 0.0;
  if (a <= kPassiveCapWidths) return std::exp(a) - kCutoffValue;
  return kCapValue * (1.0 + (a - kPassiveCapWidths)) - kCutoffValue;
}

}  // namespace

double passive_torque_Nm(const PassiveJointParams& p, double q_rad, double qd_rad_s) noexcept {
  const double inv_w = 1.0 / p.edge_width_rad;
  const double lower = edge_term((p.rom_min_rad - q_rad) * inv_w);
  const double upper = edge_term((q_rad - p.rom_max_rad) * inv_w);
  return p.edge_torque_Nm * (lower - upper) - p.damping_Nm_s_rad * qd_rad_s;
}

}  // namespace llrr::sim
