#include "firmware/referencing/homing_config.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "firmware/safety/supervisor.h"
#include "sim/yaml/config_reader.h"

namespace llrr::firmware {
namespace {

using sim::yaml::ConfigReader;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr const char* kJointKeys[] = {"hip", "knee", "ankle"};
// How far beyond its hard limit a stop may be: the hard limits are the last line before the
// mechanics, a few degrees inside them; 30 deg is no longer the same joint's drawing.
constexpr double kStopBeyondHardMax_deg = 30.0;
// The joint must end its back-off this far inside its soft limits: the session refuses to
// enable a joint outside them.
constexpr double kParkMargin_deg = 1.0;

// Shortest readable form of a number for messages (4, 0.35, 1e-05).
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::string deg_text(double rad) { return num(rad / kDeg); }

void visit_joint(ConfigReader r, const JointSafetyLimits& l, HomingJointConfig& c) {
  std::string stop;
  r.required_text("stop", stop);
  if (stop != "min" && stop != "max") r.fail("stop", stop, "expected min or max (the mechanical stop to home against)");
  c.at_max = stop == "max";

  const double hard_deg = (c.at_max ? l.hard_max_rad : l.hard_min_rad) / kDeg;
  double stop_deg = 0.0;
  if (c.at_max) {
    r.required_number("stop_deg", stop_deg, hard_deg, hard_deg + kStopBeyondHardMax_deg, "deg (at or beyond hard_max_deg)");
  } else {
    r.required_number("stop_deg", stop_deg, hard_deg - kStopBeyondHardMax_deg, hard_deg, "deg (at or beyond hard_min_deg)");
  }
  c.stop_rad = stop_deg * kDeg;

  double speed_deg_s = 5.0;
  r.number("approach_speed_deg_s", speed_deg_s, 0.5, 30.0, "deg/s");
  c.approach_rad_s = speed_deg_s * kDeg;

  r.required_number("current_threshold_A", c.current_threshold_A, 0.1, l.current_max_A,
                    "A (at most the joint's limits.current_max_A)");
  c.current_cap_A = std::min(1.5 * c.current_threshold_A, l.current_max_A);
  r.number("current_cap_A", c.current_cap_A, 0.1, l.current_max_A, "A (at most the joint's limits.current_max_A)");
  if (!(c.current_cap_A >= 1.1 * c.current_threshold_A)) {
    r.fail("current_cap_A", num(c.current_cap_A),
           "must be at least 1.1 x current_threshold_A = " + num(1.1 * c.current_threshold_A) +
               " A: the contact current must reach the threshold whatever the winding's resistance");
  }

  double hold_ms = 50.0;
  r.number("hold_ms", hold_ms, 5.0, 2000.0, "ms");
  c.hold_s = hold_ms * 1e-3;

  // Default: back off to 2 deg inside the soft limit on the stop's side.
  const double soft_rad = c.at_max ? l.soft_max_rad : l.soft_min_rad;
  double backoff_deg = std::fabs(c.stop_rad - soft_rad) / kDeg + 2.0;
  r.number("backoff_deg", backoff_deg, 0.5, 90.0, "deg");
  c.backoff_rad = backoff_deg * kDeg;
  const double park_rad = c.at_max ? c.stop_rad - c.backoff_rad : c.stop_rad + c.backoff_rad;
  const double margin = kParkMargin_deg * kDeg;
  if (!(park_rad >= l.soft_min_rad + margin && park_rad <= l.soft_max_rad - margin)) {
    r.fail("backoff_deg", num(backoff_deg),
           "leaves the joint at " + deg_text(park_rad) + " deg, not within its soft limits [" +
               deg_text(l.soft_min_rad) + ", " + deg_text(l.soft_max_rad) + "] deg with " +
               num(kParkMargin_deg) + " deg to spare (the session would refuse to enable there)");
  }

  // Default: from anywhere between the stops to this one, plus the clearing move and 5 deg.
  const double span_deg = (l.hard_max_rad - l.hard_min_rad) / kDeg + 2.0 * std::fabs(stop_deg - hard_deg);
  double travel_deg = span_deg + 7.0;
  r.number("travel_max_deg", travel_deg, 1.0, 360.0, "deg");
  c.travel_max_rad = travel_deg * kDeg;

  double vmax_deg_s = std::max(2.0 * speed_deg_s, speed_deg_s + 10.0);
  r.number("velocity_max_deg_s", vmax_deg_s, 1.0, 2000.0, "deg/s");
  if (!(vmax_deg_s >= 1.5 * speed_deg_s)) {
    r.fail("velocity_max_deg_s", num(vmax_deg_s),
           "must be at least 1.5 x approach_speed_deg_s = " + num(1.5 * speed_deg_s) +
               " deg/s (tracking overshoot must not trip it)");
  }
  c.velocity_max_rad_s = vmax_deg_s * kDeg;

  // Default: the whole travel, the clearing move and the back-off at the approach speed,
  // half as long again, plus 2 s for the contact and the settling.
  c.timeout_s = 1.5 * (travel_deg + 2.0 + backoff_deg) / speed_deg_s + 2.0;
  r.number("timeout_s", c.timeout_s, 0.1, 600.0, "s");
  const double needed_s = (backoff_deg + 2.0) / speed_deg_s + c.hold_s;
  if (!(c.timeout_s > needed_s)) {
    r.fail("timeout_s", num(c.timeout_s),
           "shorter than the clearing move and the back-off alone (" + num(needed_s) + " s)");
  }
  r.finish();
}

}  // namespace

void visit_homing_config(ConfigReader r, const SafetyLimits& limits, HomingBoardConfig& c) {
  for (std::size_t j = 0; j < 3; ++j) visit_joint(r.required_child(kJointKeys[j]), limits.joints[j], c.joints[j]);
  r.finish();
}

}  // namespace llrr::firmware
