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

// Appends rather than chaining operator+: GCC 12 reports a false -Wrestrict on the chain.
void append_vector(std::string& out, const sim::Vec3& v) {
  out += '[';
  for (Eigen::Index k = 0; k < 3; ++k) {
    if (k > 0) out += ", ";
    out += number(v[k]);
  }
  out += ']';
}

}  // namespace

std::string dynamics_json(const sim::RobotParams& params, const std::array<double, sim::kJointCount>& q_rad,
                          const std::array<double, sim::kJointCount>& qd_rad_s) {
  const sim::RigidModel model(params);
  sim::RigidTerms terms;
  model.compute(sim::Vec3(q_rad[0], q_rad[1], q_rad[2]), sim::Vec3(qd_rad_s[0], qd_rad_s[1], qd_rad_s[2]), terms);
  std::string out = "{\"M\": [";
  for (Eigen::Index r = 0; r < 3; ++r) {
    if (r > 0) out += ", ";
    append_vector(out, terms.M.row(r).transpose());
  }
  out += "], \"C_qd\": ";
  append_vector(out, terms.C_qd);
  out += ", \"G\": ";
  append_vector(out, terms.G);
  out += '}';
  return out;
}

}  // namespace llrr::tools
