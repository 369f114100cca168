#include "firmware/config/board_config.h"

#include <cmath>
#include <filesystem>
#include <numbers>

#include "sim/params/robot_params_yaml.h"

namespace llrr::firmware {
namespace {

using sim::yaml::ConfigReader;
using sim::yaml::ConfigError;

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr const char* kJointKeys[] = {"hip", "knee", "ankle"};

void visit_loop(ConfigReader r, LoopConfig& c, SafetyLimits& limits) {
  r.number("rate_hz", c.rate_hz, 50.0, 10000.0, "Hz");
  r.integer("max_consecutive_overruns", limits.max_consecutive_overruns, 1, 1000);
  r.boolean("realtime", c.realtime);
  r.integer("fifo_priority", c.fifo_priority, 0, 99);
  r.integer("cpu", c.cpu, -1, 1023);
  r.finish();
}

void visit_plant(ConfigReader r, PlantBackendConfig& c) {
  r.number("dt_s", c.options.dt_s, 1e-6, 1e-3, "s");
  r.boolean("links", c.options.links);
  r.boolean("gravity", c.options.gravity);
  r.boolean("rotor_inertia", c.options.rotor_inertia);
  r.boolean("friction", c.options.friction);
  r.number("enable_delay_s", c.enable_delay_s, 0.0, 1.0, "s");
  r.number("drive_trip_current_A", c.drive_trip_current_A, 0.0, 1000.0, "A");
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
  r.finish();
}

void visit_backend(ConfigReader r, BackendConfig& c) {
  r.choice("type", c.type, {"plant", "socketcan"});
  ConfigReader plant = r.child("plant");
  visit_plant(plant, c.plant);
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
  r.finish();
}

void visit_joint_limits(ConfigReader r, JointSafetyLimits& l) {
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
  r.required_number("current_max_A", l.current_max_A, 0.1, 1000.0, "A");
  deg("tracking_error_max_deg", l.tracking_error_max_rad, 0.1, 90.0, "deg");
  double jump = l.encoder_jump_max_rad / kDeg;
  r.number("encoder_jump_max_deg", jump, 0.01, 90.0, "deg");
  l.encoder_jump_max_rad = jump * kDeg;
  // The ordering hard_min < soft_min < soft_max < hard_max is what makes a soft limit a
  // warning before the hard one; refuse a file that gets it wrong.
  if (!(l.hard_min_rad < l.soft_min_rad)) {
    r.fail("soft_min_deg", std::to_string(l.soft_min_rad / kDeg), "must be above hard_min_deg");
  }
  if (!(l.soft_min_rad < l.soft_max_rad)) {
    r.fail("soft_max_deg", std::to_string(l.soft_max_rad / kDeg), "must be above soft_min_deg");
  }
  if (!(l.soft_max_rad < l.hard_max_rad)) {
    r.fail("hard_max_deg", std::to_string(l.hard_max_rad / kDeg), "must be above soft_max_deg");
  }
  r.finish();
}

void visit_limits(ConfigReader r, SafetyLimits& l) {
  for (std::size_t j = 0; j < 3; ++j) {
    ConfigReader jr = r.required_child(kJointKeys[j]);
    visit_joint_limits(jr, l.joints[j]);
  }
  r.integer("frozen_encoder_cycles", l.frozen_encoder_cycles, 2, 100000);
  double frozen_speed = l.frozen_min_ref_speed_rad_s / kDeg;
  r.number("frozen_min_ref_speed_deg_s", frozen_speed, 0.1, 1000.0, "deg/s");
  l.frozen_min_ref_speed_rad_s = frozen_speed * kDeg;
  double stale_ms = static_cast<double>(l.stale_timeout_ns) * 1e-6;
  r.number("stale_timeout_ms", stale_ms, 0.1, 1000.0, "ms");
  l.stale_timeout_ns = static_cast<hal::TimeNs>(std::llround(stale_ms * 1e6));
  double enable_ms = static_cast<double>(l.enable_timeout_ns) * 1e-6;
  r.number("enable_timeout_ms", enable_ms, 1.0, 10000.0, "ms");
  l.enable_timeout_ns = static_cast<hal::TimeNs>(std::llround(enable_ms * 1e6));
  r.number("stop_time_s", l.stop_time_s, 0.01, 10.0, "s");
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
  visit_backend(r.required_child("backend"), c.backend);
  visit_encoders(r.child("encoders"), c.encoders);
  {
    ConfigReader cs = r.child("current_sensor");
    cs.number("resolution_A", c.current_resolution_A, 0.0, 10.0, "A");
    cs.finish();
  }
  visit_estimator(r.child("estimator"), c.estimator);
  visit_limits(r.required_child("limits"), c.limits);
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

BoardConfig load_board_config(const std::string& path) {
  ConfigReader r = ConfigReader::load_file(path);
  BoardConfig c;
  c.file = path;
  const std::string base = std::filesystem::path(path).parent_path().string();
  visit_board_config(r, base.empty() ? std::string(".") : base, c);
  return c;
}

}  // namespace llrr::firmware
