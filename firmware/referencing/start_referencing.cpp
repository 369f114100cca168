#include "firmware/referencing/start_referencing.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "firmware/loop/cycle_pacer.h"
#include "firmware/referencing/homing.h"
#include "firmware/referencing/joint_sensor_referencing.h"
#include "sim/dynamics/rigid_model.h"

namespace llrr::firmware {
namespace {

constexpr double kRadToDeg = 57.29577951308232;

// Shortest readable form of a number for messages (4, 0.35, 1e-05).
std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

std::string describe_failure(const HomingCycle& h, const BoardConfig& board, double t_s) {
  const HomingFailure f = h.failure();
  const int j = h.failure_joint();
  std::string what = std::string(homing_failure_name(f));
  if (j >= 0) what += std::string(" on the ") + hal::kJointNames[static_cast<std::size_t>(j)];
  what += " at t = " + num(t_s) + " s";
  const double v = h.failure_value();
  switch (f) {
    case HomingFailure::kTravelLimit:
      what += ": moved " + num(v * kRadToDeg) + " deg from where homing found it without meeting its stop (travel_max_deg " +
              num(board.homing->joints[static_cast<std::size_t>(j)].travel_max_rad * kRadToDeg) +
              "): is the stop where homing.stop_deg says?";
      break;
    case HomingFailure::kBlocked:
      what += ": the joint met resistance " + num(v * kRadToDeg) +
              " deg from where homing found it, before it could reach its stop (blocked, or an obstacle)";
      break;
    case HomingFailure::kTimeout: what += ": the joint's homing took " + num(v) + " s"; break;
    case HomingFailure::kOvercurrent: what += ": measured " + num(v) + " A"; break;
    case HomingFailure::kOverspeed: what += ": " + num(v * kRadToDeg) + " deg/s"; break;
    default: break;
  }
  return what + "; the drives were disabled";
}

// Homes every joint, drives on, at the loop's rate on the session's clock.
void run_homing(const BoardConfig& board, hal::RobotHardware& hardware, hal::Clock& clock,
                const std::atomic<int>* stop_signals, ReferencingOutcome& out) {
  HomingCycle cycle(homing_plan(board));
  const auto period_ns = static_cast<hal::TimeNs>(std::llround(1e9 / board.loop.rate_hz));
  double cap_s = 5.0;
  for (const HomingJointConfig& c : board.homing->joints) cap_s += c.timeout_s + kHomingSettleS;
  const auto max_cycles = static_cast<std::uint64_t>(std::ceil(cap_s * board.loop.rate_hz));
  CyclePacer pacer(period_ns);
  pacer.start(out.first_read_ns + period_ns);
  hal::Command cmd{};
  hal::TimeNs last = out.first_read_ns;
  int overruns = 0;
  for (std::uint64_t k = 0; k < max_cycles && !cycle.done(); ++k) {
    const hal::TimeNs due = pacer.next_ns();
    clock.sleep_until(due);
    const hal::TimeNs now = clock.now();
    const double dt_s = std::clamp(1e-9 * static_cast<double>(now - last), 0.5e-9 * static_cast<double>(period_ns),
                                   2e-9 * static_cast<double>(period_ns));
    last = now;
    hardware.read(now, out.last);
    if (stop_signals != nullptr && stop_signals->load(std::memory_order_relaxed) > 0) cycle.request_operator_stop();
    cycle.step(now, dt_s, overruns, out.last, cmd);
    hardware.write(now, due + period_ns, cmd);
    overruns = pacer.finish(clock.now()) > 0 ? overruns + 1 : 0;
  }
  // Whatever ended it, the drives are released.
  hardware.write(clock.now(), clock.now() + period_ns, hal::Command{});
  out.moved = cycle.moved();
  out.t_s = 1e-9 * static_cast<double>(clock.now() - out.first_read_ns);
  for (std::size_t j = 0; j < hal::kJointCount; ++j) out.contact_current_A[j] = cycle.contact_current_A()[j];
  if (cycle.phase() == HomingCycle::Phase::kDone) {
    out.ok = true;
    out.zero_offset_counts = cycle.zero_offset_counts();
    return;
  }
  if (!cycle.done()) {
    out.failure = "homing-timeout";
    out.why = "homing did not end within its cap of " + num(cap_s) + " s; the drives were disabled";
    return;
  }
  out.failure = homing_failure_name(cycle.failure());
  out.failure_joint = cycle.failure_joint();
  out.why = describe_failure(cycle, board, 1e-9 * static_cast<double>(cycle.failure_ns() - out.first_read_ns));
}

}  // namespace

HomingPlan homing_plan(const BoardConfig& board) {
  HomingPlan p;
  p.joints = board.homing->joints;
  p.period_s = 1.0 / board.loop.rate_hz;
  p.supply_V = board.supply_V;
  p.direction = board.encoders.direction;
  p.estimator = board.estimator;
  p.enable_timeout_ns = board.limits.enable_timeout_ns;
  p.stale_timeout_ns = board.limits.stale_timeout_ns;
  p.max_consecutive_overruns = board.limits.max_consecutive_overruns;
  // The largest inertia each joint carries over the distal joints' hard ranges (the robot
  // alone: homing runs with no patient), plus the rotor's through the gearbox.
  const sim::RigidModel model(board.robot);
  Vec3 inertia = Vec3::Zero();
  for (int a = 0; a <= 8; ++a) {
    for (int b = 0; b <= 8; ++b) {
      const auto& lk = board.limits.joints[1];
      const auto& la = board.limits.joints[2];
      const Vec3 q(0.0, lk.hard_min_rad + (lk.hard_max_rad - lk.hard_min_rad) * a / 8.0,
                   la.hard_min_rad + (la.hard_max_rad - la.hard_min_rad) * b / 8.0);
      const Mat3 m = model.mass_matrix(q);
      for (int j = 0; j < 3; ++j) inertia[j] = std::max(inertia[j], m(j, j));
    }
  }
  for (int j = 0; j < 3; ++j) {
    const auto k = static_cast<std::size_t>(j);
    const auto& d = board.robot.drives[k];
    p.resistance_Ohm[j] = d.resistance_Ohm;
    p.back_emf_V_s_rad[j] = d.back_emf_V_s * d.gear_ratio;
    p.torque_per_amp_Nm_A[j] = d.torque_constant_Nm_A * d.gear_ratio;
    p.inertia_kg_m2[j] = inertia[j] + d.gear_ratio * d.gear_ratio * d.rotor_inertia_kg_m2;
    p.current_limit_A[k] = board.limits.joints[k].current_max_A;
  }
  return p;
}

std::optional<std::string> homing_refusal(const BoardConfig& board, bool home) {
  const bool needs_homing = !board.joint_sensors && !board.encoders.absolute;
  if (!home) {
    if (!needs_homing) return std::nullopt;
    return "the board " + board.file +
           " has no joint_sensors and its encoders are incremental (encoders.absolute: false): its joints must be "
           "homed against their end stops first, with --home, on a commissioning board (commissioning: "
           "true, no patient attached)";
  }
  if (board.joint_sensors) {
    return "--home is not applicable: the board " + board.file +
           " has joint_sensors, which reference the joints at every start";
  }
  if (board.encoders.absolute) {
    return "--home is not applicable: the board " + board.file +
           " has absolute encoders (encoders.absolute: true), whose zero_offset_counts hold from power-up";
  }
  if (!board.commissioning) {
    return "--home refused: the board " + board.file +
           " says a patient is attached (commissioning: false); homing drives every joint into its mechanical stop "
           "and is only done on the robot alone (commissioning: true)";
  }
  if (!board.homing) {
    return "--home: the board " + board.file +
           " has no homing: section (per joint: stop, stop_deg, current_threshold_A; firmware/README.md)";
  }
  return std::nullopt;
}

JointSensorGeometry joint_sensor_geometry(const BoardConfig& board) {
  JointSensorGeometry g;
  if (!board.joint_sensors) return g;
  const JointSensorBoardConfig& s = *board.joint_sensors;
  g.present = true;
  g.lost_timeout_ns = static_cast<hal::TimeNs>(std::llround(s.lost_timeout_s * 1e9));
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    JointSensorJoint& js = g.joints[j];
    js.bits = s.bits[j];
    js.zero_offset_counts = s.zero_offset_counts[j];
    js.direction = s.direction[j];
    js.window_centre_rad = 0.5 * (board.limits.joints[j].hard_min_rad + board.limits.joints[j].hard_max_rad);
    js.tolerance_rad = s.tolerance_rad;
  }
  return g;
}

ReferencingOutcome reference_joints(const BoardConfig& board, hal::RobotHardware& hardware, hal::Clock& clock,
                                    bool home, const std::atomic<int>* stop_signals) {
  ReferencingOutcome out;
  out.zero_offset_counts = board.estimator.zero_offset_counts;
  out.first_read_ns = clock.now();
  hardware.read(out.first_read_ns, out.last);
  if (!board.joint_sensors) {
    if (board.encoders.absolute) {
      out.method = "absolute";
      out.ok = true;
      return out;
    }
    out.method = "homing";
    if (auto why = homing_refusal(board, home)) {
      out.why = *why;
      return out;
    }
    run_homing(board, hardware, clock, stop_signals, out);
    return out;
  }
  out.method = "joint-sensor";
  JointSensorReferencer referencer;
  referencer.configure(joint_sensor_geometry(board), board.estimator);
  const auto period_ns = static_cast<hal::TimeNs>(std::llround(1e9 / board.loop.rate_hz));
  const auto timeout_ns = static_cast<hal::TimeNs>(std::llround(board.joint_sensors->reference_timeout_s * 1e9));
  hal::TimeNs now = out.first_read_ns;
  while (!referencer.update(out.last)) {
    if (now - out.first_read_ns >= timeout_ns) {
      std::string missing;
      for (std::size_t j = 0; j < hal::kJointCount; ++j) {
        if (referencer.referenced(j)) continue;
        missing += (missing.empty() ? "" : ", ") + std::string(hal::kJointNames[j]) +
                   (referencer.reported_not_ok(j) ? " (its sensor reports not-ok)" : " (no fresh sample)");
      }
      out.why = "joints not referenced: no ok joint-sensor sample within reference_timeout_ms = " +
                std::to_string(std::llround(board.joint_sensors->reference_timeout_s * 1e3)) + " from " + missing;
      return out;
    }
    now += period_ns;
    clock.sleep_until(now);
    hardware.read(clock.now(), out.last);
  }
  out.ok = true;
  out.t_s = 1e-9 * static_cast<double>(now - out.first_read_ns);
  out.zero_offset_counts = referencer.zero_offset_counts();
  return out;
}

}  // namespace llrr::firmware
