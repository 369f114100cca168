#include "host_tools/llrr_sim/dynamics_command.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "sim/dynamics/rigid_model.h"

namespace llrr::tools {
namespace {

std::string number(double v) {
  // JSON has no inf/nan; a non-finite term means a broken parameter set, not a number to print.
  if (!std::isfinite(v)) throw std::runtime_error("dynamics: a term is not finite (check --params)");
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

std::string vector_json(const sim::Vec3& v) {
  return "[" + number(v[0]) + ", " + number(v[1]) + ", " + number(v[2]) + "]";
}

}  // namespace

std::string dynamics_json(const sim::RobotParams& params, const std::array<double, sim::kJointCount>& q_rad,
                          const std::array<double, sim::kJointCount>& qd_rad_s) {
  const sim::RigidModel model(params);
  sim::RigidTerms terms;
  model.compute(sim::Vec3(q_rad[0], q_rad[1], q_rad[2]), sim::Vec3(qd_rad_s[0], qd_rad_s[1], qd_rad_s[2]), terms);
  std::string out = "{\"M\": [";
  for (Eigen::Index r = 0; r < 3; ++r) {
    out += (r == 0 ? "" : ", ");
    out += vector_json(terms.M.row(r).transpose());
  }
  out += "], \"C_qd\": " + vector_json(terms.C_qd) + ", \"G\": " + vector_json(terms.G) + "}";
  return out;
}

}  // namespace llrr::tools
