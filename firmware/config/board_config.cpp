#include "firmware/config/board_config.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>

#include "firmware/config/posture_check.h"
#include "firmware/loop/overrun_window.h"
#include "firmware/trajectory/soft_stop.h"
#include "hal/angle_counts.h"
#include "sim/params/robot_params_yaml.h"

namespace llrr::firmware {
namespace {

using sim::yaml::ConfigReader;
using sim::yaml::ConfigError;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr const char* kJointKeys[] = {"hip", "knee", "ankle"};

std::string num(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

// Refuses `value` above `ceiling` (SafetyCeilings; the rationale is the README's table).
void ceiling(ConfigReader& r, const char* key, double value, double ceiling, const char* unit, const char* why) {
  if (value > ceiling * (1.0 + 1e-12)) {  // degrees went through radians
    r.fail(key, num(value), std::string("above its ceiling of ").append(num(ceiling)).append(" ").append(unit)
                                .append(": ").append(why));
  }
}

// The same for a quantity derived from the key's value (a gap, a span): the error shows the
// key's own value, then the quantity and its ceiling.
void derived_ceiling(ConfigReader& r, const char* key, double key_value, const std::string& quantity, double value,
                     double ceiling, const char* unit, const char* why) {
  if (value > ceiling * (1.0 + 1e-12)) {  // degrees went through radians
    r.fail(key, num(key_value), quantity + " is " + num(value) + " " + unit + ", above its ceiling of " + num(ceiling) +
                                    " " + unit + ": " + why);
  }
}

void visit_loop(ConfigReader r, LoopConfig& c, SafetyLimits& limits) {
  r.number("rate_hz", c.rate_hz, 50.0, 10000.0, "Hz");
  r.integer("max_consecutive_overruns", limits.max_consecutive_overruns, 1, 1000);
  ceiling(r, "max_consecutive_overruns", static_cast<double>(limits.max_consecutive_overruns),
          SafetyCeilings::kConsecutiveOverrunsWindow_s * c.rate_hz, "overruns (100 ms of cycles at rate_hz)",
          "a stalled loop must be caught before the drives have run on its last command that long");
  r.integer("max_overruns_in_window", limits.max_overruns_in_window, 1, OverrunWindow::kMaxCycles);
  r.integer("overrun_window_cycles", limits.overrun_window_cycles, 1, OverrunWindow::kMaxCycles);
  if (limits.max_overruns_in_window > limits.overrun_window_cycles) {
    r.fail("max_overruns_in_window", std::to_string(limits.max_overruns_in_window),
           "more than the window's overrun_window_cycles (" + std::to_string(limits.overrun_window_cycles) + ")");
  }
  r.boolean("realtime", c.realtime);
  r.integer("fifo_priority", c.fifo_priority, 0, 99);
  r.integer("cpu", c.cpu, -1, 1023);
  r.finish();
}

void visit_plant(ConfigReader r, const std::string& base_dir, PlantBackendConfig& c) {
  r.number("dt_s", c.options.dt_s, 1e-6, 1e-3, "s");
  r.boolean("links", c.options.links);
  r.boolean("gravity", c.options.gravity);
  r.boolean("rotor_inertia", c.options.rotor_inertia);
  r.boolean("friction", c.options.friction);
  r.number("enable_delay_s", c.enable_delay_s, 0.0, 1.0, "s");
  r.number("drive_trip_current_A", c.drive_trip_current_A, 0.0, 1000.0, "A");
  double timeout_ms = c.command_timeout_s * 1e3;
  r.number("command_timeout_ms", timeout_ms, 0.0, 1000.0, "ms");
  c.command_timeout_s = timeout_ms * 1e-3;
  r.choice("disabled_bridge", c.disabled_bridge, {"brake", "float"});
  r.number("current_noise_A", c.current_noise_A, 0.0, 10.0, "A");
  std::int64_t seed = static_cast<std::int64_t>(c.noise_seed);
  r.integer("noise_seed", seed, 0, std::int64_t{1} << 62);
  c.noise_seed = static_cast<std::uint64_t>(seed);
  if (r.has("initial_q_deg")) {
    std::array<double, 3> q0_deg{};
    r.required_numbers("initial_q_deg", q0_deg, -360.0, 360.0, "deg");
    c.initial_q_rad = std::array<double, 3>{q0_deg[0] * kDeg, q0_deg[1] * kDeg, q0_deg[2] * kDeg};
  }
  if (r.has("world")) {
    std::string world;
    r.text("world", world);
    if (world.empty()) r.fail("world", world, "must name a world file (relative to the board file)");
    std::filesystem::path wp(world);
    if (wp.is_relative()) wp = std::filesystem::path(base_dir) / wp;
    c.world = wp.lexically_normal().string();
  }
  r.finish();
}

void visit_backend(ConfigReader r, const std::string& base_dir, BackendConfig& c) {
  r.choice("type", c.type, {"plant", "socketcan"});
  ConfigReader plant = r.child("plant");
  visit_plant(plant, base_dir, c.plant);
  if (r.has("socketcan")) {
    ConfigReader sc = r.child("socketcan");
    c.socketcan = sc;
  } else if (c.type == "socketcan") {
    r.fail("socketcan", "<missing>", "required section when type is socketcan");
  } else {
    (void)r.child("socketcan");
  }
  r.finish();
}

void visit_encoders(ConfigReader r, EncoderBoardConfig& c) {
  r.integer("counts_per_motor_rev", c.counts_per_motor_rev, 4, std::int64_t{1} << 24);
  std::array<double, 3> zero{};
  for (std::size_t j = 0; j < 3; ++j) zero[j] = c.zero_offset_counts[j];
  r.numbers("zero_offset_counts", zero, -2147483648.0, 2147483647.0, "counts");
  for (std::size_t j = 0; j < 3; ++j) {
    if (zero[j] != std::floor(zero[j])) r.fail("zero_offset_counts", std::to_string(zero[j]), "expected integers");
    c.zero_offset_counts[j] = static_cast<std::int32_t>(zero[j]);
  }
  std::array<double, 3> dir{};
  for (std::size_t j = 0; j < 3; ++j) dir[j] = c.direction[j];
  r.numbers("direction", dir, -1.0, 1.0);
  for (std::size_t j = 0; j < 3; ++j) {
    if (dir[j] != 1.0 && dir[j] != -1.0) {
      r.fail("direction", std::to_string(dir[j]), "each element must be 1 or -1");
    }
    c.direction[j] = static_cast<int>(dir[j]);
  }
  r.boolean("absolute", c.absolute);
  r.finish();
}

// Three integers each in [min, max] (a list in the file).
std::array<int, 3> integer_triple(ConfigReader& r, const char* key, std::array<int, 3> value, double min, double max,
                                  const char* unit) {
  std::array<double, 3> v{};
  for (std::size_t j = 0; j < 3; ++j) v[j] = value[j];
  r.numbers(key, v, min, max, unit);
  for (std::size_t j = 0; j < 3; ++j) {
    if (v[j] != std::floor(v[j])) r.fail(key, std::to_string(v[j]), "expected integers");
    value[j] = static_cast<int>(v[j]);
  }
  return value;
}

void visit_joint_sensors(ConfigReader r, const BoardConfig& board, JointSensorBoardConfig& c) {
  // The wire carries 14 bits (PROTOCOL.md, JOINT_SENSOR_<JOINT>); the plant takes up to 16.
  const bool can = board.backend.type == "socketcan";
  const double max_bits = can ? 14.0 : 16.0;
  c.bits = integer_triple(r, "bits", c.bits, 1.0, 16.0, "bits");
  for (std::size_t j = 0; j < 3; ++j) {
    if (c.bits[j] > max_bits) {
      r.fail("bits", std::to_string(c.bits[j]),
             "at most 14 on a CAN board (the JOINT_SENSOR frame carries 14 bits of angle)");
    }
  }
  std::array<int, 3> zero{};
  for (std::size_t j = 0; j < 3; ++j) zero[j] = c.zero_offset_counts[j];
  zero = integer_triple(r, "zero_offset_counts", zero, 0.0, 65535.0, "counts");
  for (std::size_t j = 0; j < 3; ++j) {
    if (zero[j] >= (1 << c.bits[j])) {
      r.fail("zero_offset_counts", std::to_string(zero[j]),
             "must be below 2^bits = " + std::to_string(1 << c.bits[j]) + " (a reading of the sensor)");
    }
    c.zero_offset_counts[j] = zero[j];
  }
  c.direction = integer_triple(r, "direction", c.direction, -1.0, 1.0, "");
  for (std::size_t j = 0; j < 3; ++j) {
    if (c.direction[j] != 1 && c.direction[j] != -1) {
      r.fail("direction", std::to_string(c.direction[j]), "each element must be 1 or -1");
    }
  }
  double backlash_deg = c.backlash_rad / kDeg;
  r.required_number("backlash_deg", backlash_deg, 0.0, 5.0, "deg");
  c.backlash_rad = backlash_deg * kDeg;
  double tol_deg = c.tolerance_rad / kDeg;
  r.required_number("tolerance_deg", tol_deg, 0.001, 10.0, "deg");
  ceiling(r, "tolerance_deg", tol_deg, SafetyCeilings::kJointSensorTolerance_deg, "deg",
          "a gear slip or a dead motor encoder would go unseen while the joint moves that far");
  c.tolerance_rad = tol_deg * kDeg;
  for (std::size_t j = 0; j < 3; ++j) {
    const double floor_rad = joint_sensor_tolerance_floor_rad(c, j, board.encoders.counts_per_motor_rev,
                                                              board.robot.drives[j].gear_ratio);
    if (c.tolerance_rad < floor_rad) {
      r.fail("tolerance_deg", std::to_string(tol_deg),
             std::string("below the ") + kJointKeys[j] + "'s floor of " + std::to_string(floor_rad / kDeg) +
                 " deg (backlash + 2 x (joint-sensor count + motor-encoder count at the joint)): a healthy "
                 "joint would trip it");
    }
  }
  double lost_ms = c.lost_timeout_s * 1e3;
  r.number("lost_timeout_ms", lost_ms, 1.0, 1000.0, "ms");
  ceiling(r, "lost_timeout_ms", lost_ms, SafetyCeilings::kJointSensorLostTimeout_ms, "ms",
          "20 samples at 200 Hz: the cross-check is off meanwhile");
  c.lost_timeout_s = lost_ms * 1e-3;
  double ref_ms = c.reference_timeout_s * 1e3;
  r.number("reference_timeout_ms", ref_ms, 1.0, 10000.0, "ms");
  c.reference_timeout_s = ref_ms * 1e-3;
  r.finish();
}

void visit_joint_limits(ConfigReader r, std::size_t j, BoardConfig& board) {
  JointSafetyLimits& l = board.limits.joints[j];
  using C = SafetyCeilings;
  auto deg = [&r](const char* key, double& rad, double min, double max, const char* unit) {
    double v = rad / kDeg;
    r.required_number(key, v, min, max, unit);
    rad = v * kDeg;
  };
  deg("soft_min_deg", l.soft_min_rad, -180.0, 180.0, "deg");
  deg("soft_max_deg", l.soft_max_rad, -180.0, 180.0, "deg");
  deg("hard_min_deg", l.hard_min_rad, -180.0, 180.0, "deg");
  deg("hard_max_deg", l.hard_max_rad, -180.0, 180.0, "deg");
  deg("velocity_max_deg_s", l.velocity_max_rad_s, 1.0, 2000.0, "deg/s");
  ceiling(r, "velocity_max_deg_s", l.velocity_max_rad_s / kDeg, C::kVelocityMax_deg_s, "deg/s",
          "the patient profile's speed-cap ceiling; the overspeed disable sits 1.5 x above it");
  r.required_number("current_max_A", l.current_max_A, 0.1, 1000.0, "A");
  const double stall_A = stall_current_A(board, j);
  if (!(l.current_max_A < stall_A)) {
    const sim::DriveParams& d = board.robot.drives[j];
    r.fail("current_max_A", num(l.current_max_A),
           std::string("not below the ").append(kJointKeys[j]).append(" drive's stall current of ").append(num(stall_A))
               .append(" A (supply_V ").append(num(board.supply_V)).append(" V / resistance_Ohm ")
               .append(num(d.resistance_Ohm)).append(" Ohm): a held or blocked joint could never trip it"));
  }
  deg("tracking_error_max_deg", l.tracking_error_max_rad, 0.1, 90.0, "deg");
  ceiling(r, "tracking_error_max_deg", l.tracking_error_max_rad / kDeg, C::kTrackingErrorMax_deg, "deg",
          "beyond it the robot and the leg disagree by more than a CPM device's tolerance allows");
  // Optional: without it the limit does not widen with falling guidance.
  if (r.has("tracking_corridor_deg")) {
    deg("tracking_corridor_deg", l.tracking_corridor_rad, 0.1, 90.0, "deg");
    ceiling(r, "tracking_corridor_deg", l.tracking_corridor_rad / kDeg, C::kTrackingCorridor_deg, "deg",
            "a leading patient must not take the limb further off the path the exercise was checked along "
            "(its torques, its posture) before the robot stops");
    if (l.tracking_corridor_rad < l.tracking_error_max_rad * (1.0 - 1e-12)) {
      r.fail("tracking_corridor_deg", num(l.tracking_corridor_rad / kDeg),
             std::string("below tracking_error_max_deg (").append(num(l.tracking_error_max_rad / kDeg))
                 .append(" deg): the corridor at 0 % guidance is where the tracking limit widens to, never "
                         "tighter than at full guidance"));
    }
  }
  double jump = l.encoder_jump_max_rad / kDeg;
  r.number("encoder_jump_max_deg", jump, 0.01, 90.0, "deg");
  ceiling(r, "encoder_jump_max_deg", jump, C::kEncoderJumpMax_deg, "deg",
          "a larger step per sample would pass into the limits unnoticed (at 250 deg/s a sample moves 0.25 deg)");
  l.encoder_jump_max_rad = jump * kDeg;
  // Optional caps on what the controllers may ask (output_stage.h) and an exercise may need
  // (validation, feasibility); absent: no cap.
  double& torque_max_Nm = board.controller.caps.torque_max_Nm[j];
  if (r.has("torque_max_Nm")) {
    r.required_number("torque_max_Nm", torque_max_Nm, 0.1, 1000.0, "N m");
    const sim::DriveParams& d = board.robot.drives[j];
    const double at_current_max = l.current_max_A * d.gear_ratio * d.torque_constant_Nm_A;
    if (torque_max_Nm > at_current_max) {
      r.fail("torque_max_Nm", num(torque_max_Nm),
             std::string("above its ceiling of ").append(num(at_current_max))
                 .append(" N m, the torque at current_max_A (").append(num(l.current_max_A)).append(" A x Kg Km ")
                 .append(num(d.gear_ratio * d.torque_constant_Nm_A))
                 .append(" N m/A): the over-current fault would trip before the cap is reached"));
    }
  }
  if (r.has("acceleration_max_deg_s2")) {
    double a = 0.0;
    r.required_number("acceleration_max_deg_s2", a, 1.0, 100000.0, "deg/s^2");
    board.controller.caps.acceleration_max_rad_s2[j] = a * kDeg;
  }
  // The ordering hard_min < soft_min < soft_max < hard_max is what makes a soft limit a
  // warning before the hard one; refuse a file that gets it wrong.
  if (!(l.hard_min_rad < l.soft_min_rad)) {
    r.fail("soft_min_deg", num(l.soft_min_rad / kDeg), "must be above hard_min_deg");
  }
  if (!(l.soft_min_rad < l.soft_max_rad)) {
    r.fail("soft_max_deg", num(l.soft_max_rad / kDeg), "must be above soft_min_deg");
  }
  if (!(l.soft_max_rad < l.hard_max_rad)) {
    r.fail("hard_max_deg", num(l.hard_max_rad / kDeg), "must be above soft_max_deg");
  }
  const char* gap_why = "between the soft and the hard limit the joint runs on after a controlled stop begins; a "
                        "wider band lets it go that far past the range before the immediate disable";
  derived_ceiling(r, "hard_min_deg", l.hard_min_rad / kDeg, "its gap to soft_min_deg",
                  (l.soft_min_rad - l.hard_min_rad) / kDeg, C::kSoftToHardGap_deg, "deg", gap_why);
  derived_ceiling(r, "hard_max_deg", l.hard_max_rad / kDeg, "its gap to soft_max_deg",
                  (l.hard_max_rad - l.soft_max_rad) / kDeg, C::kSoftToHardGap_deg, "deg", gap_why);
  derived_ceiling(r, "hard_max_deg", l.hard_max_rad / kDeg, "the hard span hard_max_deg - hard_min_deg",
                  (l.hard_max_rad - l.hard_min_rad) / kDeg, C::kHardSpan_deg, "deg",
                  "no human joint's range of motion spans more (hip 165, knee 155, ankle 85 deg at the widest norms)");
  r.finish();
}

void visit_limits(ConfigReader r, BoardConfig& board) {
  SafetyLimits& l = board.limits;
  const double rate_hz = board.loop.rate_hz;
  using C = SafetyCeilings;
  for (std::size_t j = 0; j < 3; ++j) {
    ConfigReader jr = r.required_child(kJointKeys[j]);
    visit_joint_limits(jr, j, board);
  }
  r.integer("frozen_encoder_cycles", l.frozen_encoder_cycles, 2, 100000);
  ceiling(r, "frozen_encoder_cycles", static_cast<double>(l.frozen_encoder_cycles), C::kFrozenEncoderWindow_s * rate_hz,
          "cycles (100 ms at loop.rate_hz)",
          "a dead encoder must be caught before the blind joint has moved far (25 deg at 250 deg/s in 100 ms)");
  double frozen_speed = l.frozen_min_ref_speed_rad_s / kDeg;
  r.number("frozen_min_ref_speed_deg_s", frozen_speed, 0.1, 1000.0, "deg/s");
  ceiling(r, "frozen_min_ref_speed_deg_s", frozen_speed, C::kFrozenMinRefSpeed_deg_s, "deg/s",
          "above it the heuristic would not look during a slow CPM sweep (the built-ins' mean is 30 deg/s)");
  l.frozen_min_ref_speed_rad_s = frozen_speed * kDeg;
  double stale_ms = static_cast<double>(l.stale_timeout_ns) * 1e-6;
  r.number("stale_timeout_ms", stale_ms, 0.1, 1000.0, "ms");
  // A drive answers once per cycle: a sample is one period old when it is read, so a timeout
  // under two periods makes every cycle stale and would refuse or fault any session.
  const double floor_ms = 2e3 / rate_hz;
  if (stale_ms < floor_ms) {
    char why[160];
    std::snprintf(why, sizeof why, "under two loop periods (2 x %.3g ms at loop.rate_hz %.6g): every sample would be stale",
                  1e3 / rate_hz, rate_hz);
    r.fail("stale_timeout_ms", r.has("stale_timeout_ms") ? std::to_string(stale_ms) : "<default>", why);
  }
  ceiling(r, "stale_timeout_ms", stale_ms, C::kStaleTimeout_ms, "ms",
          "the loop runs blind meanwhile: at 250 deg/s a joint moves 5 deg, the tracking limit, in 20 ms");
  l.stale_timeout_ns = static_cast<hal::TimeNs>(std::llround(stale_ms * 1e6));
  double enable_ms = static_cast<double>(l.enable_timeout_ns) * 1e-6;
  r.number("enable_timeout_ms", enable_ms, 1.0, 10000.0, "ms");
  ceiling(r, "enable_timeout_ms", enable_ms, C::kEnableTimeout_ms, "ms",
          "drives enable in 10-100 ms; the limb sags unpowered meanwhile");
  l.enable_timeout_ns = static_cast<hal::TimeNs>(std::llround(enable_ms * 1e6));
  r.number("stop_time_s", l.stop_time_s, 0.01, 10.0, "s");
  ceiling(r, "stop_time_s", l.stop_time_s, C::kStopTime_s, "s",
          "a faulted robot stays powered this long; the soft stop itself lasts 0.25-0.33 s");
  // The supervisor ends STOPPING at stop_time_s: a stop still under way then would leave its
  // joints to a hold at a moving reference's pose. So the longest controlled stop the board's
  // velocity limits can produce (SoftStop::max_duration_s; a limit-aware stop is never longer)
  // must fit in it.
  std::size_t fastest = 0;
  for (std::size_t j = 1; j < 3; ++j) {
    if (l.joints[j].velocity_max_rad_s > l.joints[fastest].velocity_max_rad_s) fastest = j;
  }
  const SoftStopSettings stop{};
  const double longest_stop_s = SoftStop::max_duration_s(l.joints[fastest].velocity_max_rad_s, stop);
  if (l.stop_time_s < longest_stop_s * (1.0 - 1e-12)) {
    char why[320];
    std::snprintf(why, sizeof why,
                  "shorter than the longest controlled stop these limits can produce, %.4g s (from the %s's "
                  "velocity_max_deg_s %.6g at the stop's nominal deceleration of %.6g rad/s^2, at least %.6g s): "
                  "the stop would be cut short; stop_time_s must be at least %.4g s, or velocity_max_deg_s lower",
                  longest_stop_s, kJointKeys[fastest], l.joints[fastest].velocity_max_rad_s / kDeg,
                  stop.deceleration_rad_s2, stop.min_duration_s, longest_stop_s);
    r.fail("stop_time_s", num(l.stop_time_s), why);
  }
  r.finish();
}

void visit_motor_thermal(ConfigReader r, WindingThermalSettings& w) {
  r.number("thermal_resistance_K_W", w.thermal_resistance_K_W, 0.01, 100.0, "K/W");
  r.number("time_constant_s", w.time_constant_s, 1.0, 100000.0, "s");
  r.number("ambient_C", w.ambient_C, -20.0, 80.0, "degC");
  r.number("winding_limit_C", w.winding_limit_C, 60.0, 250.0, "degC");
  ceiling(r, "winding_limit_C", w.winding_limit_C, SafetyCeilings::kWindingLimit_C, "degC",
          "insulation class H, the highest of the usual classes (REFERENCES.md section 8)");
  r.number("margin_K", w.margin_K, 0.0, 100.0, "K");
  r.number("resistance_ref_C", w.resistance_ref_C, -20.0, 80.0, "degC");
  if (!(w.trip_C() > w.ambient_C)) {
    r.fail("margin_K", std::to_string(w.margin_K), "winding_limit_C - margin_K must be above ambient_C");
  }
  r.finish();
}

void visit_session_end(ConfigReader r, const SafetyLimits& limits, SessionEndBoardConfig& c) {
  if (r.has("rest_pose_deg")) {
    std::array<double, 3> deg{};
    r.required_numbers("rest_pose_deg", deg, -180.0, 180.0, "deg");
    c.rest_pose_rad = std::array<double, 3>{deg[0] * kDeg, deg[1] * kDeg, deg[2] * kDeg};
  }
  // Slow enough to be gentle on the way down; never above the slowest joint's velocity limit.
  double slowest_deg_s = 90.0;
  for (const JointSafetyLimits& l : limits.joints) slowest_deg_s = std::fmin(slowest_deg_s, l.velocity_max_rad_s / kDeg);
  double speed = c.speed_rad_s / kDeg;
  r.number("speed_deg_s", speed, 1.0, slowest_deg_s, "deg/s");
  c.speed_rad_s = speed * kDeg;
  r.number("lower_time_s", c.lower_time_s, 0.1, 10.0, "s");
  r.finish();
}

void visit_estimator(ConfigReader r, EstimatorConfig& c) {
  r.number("velocity_bandwidth_Hz", c.velocity_bandwidth_Hz, 1.0, 400.0, "Hz");
  r.number("velocity_damping", c.velocity_damping, 0.3, 3.0);
  r.finish();
}

}  // namespace

void visit_board_config(ConfigReader& r, const std::string& base_dir, BoardConfig& c) {
  r.required_text("board", c.board);
  std::string robot = "robot.yaml";
  r.required_text("robot", robot);
  std::filesystem::path rp(robot);
  if (rp.is_relative()) rp = std::filesystem::path(base_dir) / rp;
  c.robot_file = rp.lexically_normal().string();
  try {
    c.robot = sim::load_robot_params(c.robot_file);
  } catch (const ConfigError& e) {
    throw ConfigError(r.where("robot") + ": robot file '" + c.robot_file + "' refused: " + e.what());
  }
  r.choice("posture", c.posture, {"supine", "seated", "standing"});
  r.number("supply_V", c.supply_V, 1.0, 60.0, "V");
  r.number("max_session_s", c.max_session_s, 1.0, kMaxSessionCeiling_s, "s");
  visit_loop(r.child("loop"), c.loop, c.limits);
  visit_backend(r.required_child("backend"), base_dir, c.backend);
  visit_encoders(r.child("encoders"), c.encoders);
  r.boolean("commissioning", c.commissioning);
  if (r.has("joint_sensors")) {
    c.joint_sensors.emplace();
    visit_joint_sensors(r.child("joint_sensors"), c, *c.joint_sensors);
  }
  {
    ConfigReader cs = r.child("current_sensor");
    cs.number("resolution_A", c.current_resolution_A, 0.0, 10.0, "A");
    cs.finish();
  }
  visit_estimator(r.child("estimator"), c.estimator);
  visit_limits(r.required_child("limits"), c);
  visit_motor_thermal(r.child("motor_thermal"), c.limits.winding);
  visit_session_end(r.child("session_end"), c.limits, c.session_end);
  check_posture_consistency(r.child("limits"), r.child("session_end"), c);
  if (r.has("homing")) {
    c.homing.emplace();
    visit_homing_config(r.child("homing"), c.limits, *c.homing);
  }
  {
    ConfigReader ctrl = r.child("controller");
    if (ctrl.has("supply_V")) ctrl.fail("supply_V", "", "set supply_V once, at the top level of the board file");
    c.controller.supply_V = c.supply_V;
    visit_controller_config(ctrl, c.controller);
  }
  {
    ConfigReader t = r.child("telemetry");
    std::int64_t cap = static_cast<std::int64_t>(c.telemetry_ring_capacity);
    t.integer("ring_capacity", cap, 2, std::int64_t{1} << 22);
    c.telemetry_ring_capacity = static_cast<std::size_t>(cap);
    t.finish();
  }
  r.finish();

  // The estimator's geometry is the board's encoders and the robot's drives, never typed twice.
  c.estimator.counts_per_motor_rev = static_cast<double>(c.encoders.counts_per_motor_rev);
  for (std::size_t j = 0; j < 3; ++j) {
    c.estimator.zero_offset_counts[j] = c.encoders.zero_offset_counts[j];
    c.estimator.direction[j] = c.encoders.direction[j];
    c.estimator.gear_ratio[j] = c.robot.drives[j].gear_ratio;
    c.estimator.torque_constant_Nm_A[j] = c.robot.drives[j].torque_constant_Nm_A;
  }
}

double stall_current_A(const BoardConfig& board, std::size_t joint) noexcept {
  return board.supply_V / board.robot.drives[joint].resistance_Ohm;
}

double joint_sensor_tolerance_floor_rad(const JointSensorBoardConfig& s, std::size_t joint,
                                        std::int64_t counts_per_motor_rev, double gear_ratio) noexcept {
  const double sensor_rad = hal::rad_per_count(hal::joint_sensor_counts_per_rev(s.bits[joint]));
  const double motor_rad = hal::encoder_rad_per_count(static_cast<double>(counts_per_motor_rev), gear_ratio);
  return s.backlash_rad + 2.0 * (sensor_rad + motor_rad);
}

BoardConfig load_board_config(const std::string& path) {
  ConfigReader r = ConfigReader::load_file(path);
  BoardConfig c;
  c.file = path;
  const std::string base = std::filesystem::path(path).parent_path().string();
  visit_board_config(r, base.empty() ? std::string(".") : base, c);
  return c;
}

}  // namespace llrr::firmware
