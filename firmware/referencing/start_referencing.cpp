#include "firmware/referencing/start_referencing.h"

#include <cmath>

#include "firmware/referencing/joint_sensor_referencing.h"

namespace llrr::firmware {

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

ReferencingOutcome reference_joints(const BoardConfig& board, hal::RobotHardware& hardware, hal::Clock& clock) {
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
    out.why = "the board " + board.file +
              " has no joint_sensors and its encoders are incremental (encoders.absolute: false): the joints "
              "must be homed against their end stops first, which this firmware does not do yet";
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
