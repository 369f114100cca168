#include "hal/plant/plant_hardware.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/world/plant_world.h"

namespace llrr::hal {
namespace {

constexpr TimeNs kJointSensorStaggerNs = 1'000'000;  // hip +0, knee +1 ms, ankle +2 ms

PlantHardwareConfig resolved(const PlantHardwareConfig& config) {
  PlantHardwareConfig c = config;
  if (c.world) {
    c.robot = sim::plant_robot_params(*c.world);
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const sim::JointSensorParams& s = c.world->joint_sensors[j];
      if (!s.present) continue;
      if (s.bits < 1 || s.bits > 16) {
        throw std::invalid_argument("world " + c.world->path + ": joint sensor of the " + kJointNames[j] + " has " +
                                    std::to_string(s.bits) + " bits (1 to 16 fit the HAL's raw value)");
      }
      if (!(s.period_s > 0.0)) {
        throw std::invalid_argument("world " + c.world->path + ": joint sensor of the " + kJointNames[j] +
                                    " has a sampling period of " + std::to_string(s.period_s) + " s (must be > 0)");
      }
    }
  }
  for (std::size_t j = 0; j < kJointCount; ++j) c.encoders[j].gear_ratio = c.robot.drives[j].gear_ratio;
  return c;
}

}  // namespace

sim::Vec3 start_pose_rad(const PlantHardwareConfig& config) {
  if (config.start_q_rad) return *config.start_q_rad;
  if (!config.world) return config.initial_q_rad;
  const sim::Vec3& n = config.initial_q_rad;
  const auto q = sim::start_q_rad(config.world->start, {n[0], n[1], n[2]});
  return sim::Vec3(q[0], q[1], q[2]);
}

PlantHardware::PlantHardware(const PlantHardwareConfig& config)
    : config_(resolved(config)),
      plant_(std::make_unique<sim::Plant>(config_.robot, config_.options,
                                          config_.world ? sim::environment_from(*config_.world) : sim::PlantEnvironment{})),
      noise_(config_.noise_seed) {
  start();
}

bool PlantHardware::start() {
  sim::PlantState s;
  s.q_rad = start_pose_rad(config_);
  encoders_ = config_.encoders;
  if (config_.world) {
    // The counter reads its power-up value here, wherever the joint is.
    for (std::size_t j = 0; j < kJointCount; ++j) {
      plant::EncoderModel at_zero = encoders_[j];
      at_zero.zero_offset_counts = 0;
      encoders_[j].zero_offset_counts = static_cast<std::int32_t>(
          static_cast<std::uint32_t>(config_.world->encoder_start_counts[j]) -
          static_cast<std::uint32_t>(plant::encoder_counts(at_zero, s.q_rad[static_cast<Eigen::Index>(j)])));
    }
  }
  joint_sensors_ = {};
  if (config_.world) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      joint_sensors_[j].period_ns = static_cast<TimeNs>(std::llround(config_.world->joint_sensors[j].period_s * 1e9));
      joint_sensors_[j].next_sample_ns = static_cast<TimeNs>(j) * kJointSensorStaggerNs;
    }
    joint_sensor_noise_ = plant::NoiseSource(config_.world->noise_seed);
  }
  min_q_rad_ = s.q_rad;
  max_q_rad_ = s.q_rad;
  last_motion_s_ = 0.0;
  off_ref_q_rad_ = s.q_rad;
  moved_off_rad_.setZero();
  ever_on_ = {};
  plant_->reset(s, 0.0);
  plant_->set_voltage(sim::Vec3::Zero());
  tau_ext_Nm_.setZero();
  plant_->set_external_torque(tau_ext_Nm_);
  drives_ = {};
  applied_V_ = {};
  noise_ = plant::NoiseSource(config_.noise_seed);
  estop_ = false;
  has_epoch_ = false;
  epoch_ns_ = 0;
  commanded_ = false;
  last_write_ns_ = 0;
  return true;
}

void PlantHardware::stop() {
  for (auto& d : drives_) {
    d.request = false;
    d.enabled = false;
    d.duty = 0.0f;
  }
}

void PlantHardware::integrate_to(double t_s) noexcept {
  const double dt = plant_->options().dt_s;
  while (plant_->time_s() < t_s - 0.5 * dt) {
    const sim::PlantState& x = plant_->state();
    sim::Vec3 u;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const auto& p = config_.robot.drives[j];
      if (drives_[j].enabled) {
        u[static_cast<Eigen::Index>(j)] = static_cast<double>(drives_[j].duty) * config_.supply_V;
      } else if (config_.brake_when_disabled) {
        u[static_cast<Eigen::Index>(j)] = 0.0;  // shorted windings: back-EMF braking
      } else {
        // Open bridge: the terminals sit at the back-EMF, so L di/dt = -R i and no torque
        // is produced once the current has died out.
        u[static_cast<Eigen::Index>(j)] = p.back_emf_V_s * p.gear_ratio * x.qd_rad_s[static_cast<Eigen::Index>(j)];
      }
      applied_V_[j] = u[static_cast<Eigen::Index>(j)];
    }
    plant_->set_voltage(u);
    plant_->step();
    min_q_rad_ = min_q_rad_.cwiseMin(plant_->state().q_rad);
    max_q_rad_ = max_q_rad_.cwiseMax(plant_->state().q_rad);
    record_truth();
    if (config_.drive_trip_current_A > 0.0) {
      for (std::size_t j = 0; j < kJointCount; ++j) {
        if (drives_[j].enabled &&
            std::abs(plant_->state().i_A[static_cast<Eigen::Index>(j)]) > config_.drive_trip_current_A) {
          drives_[j].faults |= drive_fault::kOvercurrent;
          drives_[j].enabled = false;
        }
      }
    }
  }
}

void PlantHardware::record_truth() noexcept {
  const sim::PlantState& x = plant_->state();
  if (x.qd_rad_s.cwiseAbs().maxCoeff() >= kStandstillSpeed_rad_s) last_motion_s_ = plant_->time_s();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto e = static_cast<Eigen::Index>(j);
    if (drives_[j].enabled) {
      ever_on_[j] = true;
      off_ref_q_rad_[e] = x.q_rad[e];
      moved_off_rad_[e] = 0.0;
    } else {
      moved_off_rad_[e] = std::max(moved_off_rad_[e], std::abs(x.q_rad[e] - off_ref_q_rad_[e]));
    }
  }
}

void PlantHardware::check_command_timeout(TimeNs now) noexcept {
  if (config_.command_timeout_ns <= 0 || !commanded_) return;
  const TimeNs due = last_write_ns_ + config_.command_timeout_ns;
  if (now <= due) return;
  bool armed = false;
  for (const DriveState& d : drives_) armed = armed || (d.request && (d.faults & drive_fault::kCommandTimeout) == 0);
  if (!armed) return;
  // The drives act at the timeout's instant, not at the read that finds it: the plant runs
  // on the stale command until then and with the bridges off (braking) after.
  integrate_to(static_cast<double>(due - epoch_ns_) * 1e-9);
  for (DriveState& d : drives_) {
    if (!d.request || (d.faults & drive_fault::kCommandTimeout) != 0) continue;
    d.faults |= drive_fault::kCommandTimeout;
    d.enabled = false;
  }
}

void PlantHardware::update_drive_states(TimeNs now) noexcept {
  for (auto& d : drives_) {
    if (estop_ || d.faults != 0 || !d.request) {
      d.enabled = false;
      continue;
    }
    if (!d.enabled && now - d.request_since_ns >= config_.enable_delay_ns) d.enabled = true;
  }
}

IoStatus PlantHardware::read(TimeNs now, Feedback& out) noexcept {
  if (!has_epoch_) {
    has_epoch_ = true;
    epoch_ns_ = now;
  }
  check_command_timeout(now);
  integrate_to(static_cast<double>(now - epoch_ns_) * 1e-9);
  update_drive_states(now);

  const sim::PlantState& x = plant_->state();
  for (std::size_t j = 0; j < kJointCount; ++j) {
    DriveState& d = drives_[j];
    const auto e = static_cast<Eigen::Index>(j);
    if (d.dropped) {
      out.joints[j] = d.last;
      out.joints[j].fresh = false;
      continue;
    }
    JointFeedback f;
    const std::int32_t counts = static_cast<std::int32_t>(
        static_cast<std::uint32_t>(plant::encoder_counts(encoders_[j], x.q_rad[e])) +
        static_cast<std::uint32_t>(d.encoder_offset));
    f.encoder_counts = d.frozen ? d.frozen_counts : counts;
    double i = x.i_A[e];
    if (config_.current_noise_A > 0.0) i += config_.current_noise_A * noise_.gaussian();
    if (d.current_forced) i = d.forced_current_A;
    f.current_A = plant::quantize_current(i, config_.current_resolution_A);
    f.faults = d.faults;
    f.status = static_cast<std::uint16_t>(
        (estop_ ? status::kSafeTorqueOff : status::kReady | status::kMotorPower) |
        (d.enabled ? status::kEnabled : 0u) | (d.faults != 0 ? status::kFault : 0u));
    f.sample_time_ns = now;
    f.fresh = true;
    sample_joint_sensor(j, now, f);
    d.last = f;
    out.joints[j] = f;
  }
  out.estop_pressed = estop_;
  out.link_errors = 0;
  return IoStatus::kOk;
}

void PlantHardware::sample_joint_sensor(std::size_t j, TimeNs now, JointFeedback& f) noexcept {
  JointSensorState& s = joint_sensors_[j];
  if (config_.world && config_.world->joint_sensors[j].present && now - epoch_ns_ >= s.next_sample_ns) {
    const sim::JointSensorParams& p = config_.world->joint_sensors[j];
    // Every due sample but the latest is overwritten unread, so only the latest is drawn.
    while (s.next_sample_ns <= now - epoch_ns_) s.next_sample_ns += s.period_ns;
    if (!s.stuck || !s.ok) {
      const double t_s = plant_->time_s();
      const double burst_rad = t_s < s.burst_until_s ? s.burst_std_rad : 0.0;
      const double std_rad = std::sqrt(p.noise_rad * p.noise_rad + burst_rad * burst_rad);
      const double noise_rad = std_rad > 0.0 ? std_rad * joint_sensor_noise_.gaussian() : 0.0;
      const double angle_rad =
          plant_->state().q_rad[static_cast<Eigen::Index>(j)] + p.offset_error_rad + s.jump_rad + noise_rad;
      s.raw = plant::joint_sensor_raw(p.bits, p.zero_offset_counts, p.direction, angle_rad);
      s.ok = true;
    }
    s.time_ns = now;
    f.joint_sensor_fresh = true;
  }
  f.joint_sensor_raw = s.raw;
  f.joint_sensor_ok = s.ok;
  f.joint_sensor_time_ns = s.time_ns;
}

IoStatus PlantHardware::write(TimeNs now, TimeNs /*deadline*/, const Command& cmd) noexcept {
  // A write the watchdog has not yet judged (no read since the timeout passed) is judged first.
  if (has_epoch_) check_command_timeout(now);
  commanded_ = true;
  last_write_ns_ = now;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    DriveState& d = drives_[j];
    const JointCommand& c = cmd.joints[j];
    if (c.enable && !d.request) {
      // A fresh enable request after a release is what clears the drive's sticky faults.
      d.faults = 0;
      d.request_since_ns = now;
    }
    d.request = c.enable;
    if (!c.enable) d.enabled = false;
    d.duty = std::isfinite(c.duty) ? std::clamp(c.duty, -1.0f, 1.0f) : 0.0f;
  }
  return IoStatus::kOk;
}

void PlantHardware::inject_encoder_offset(std::size_t joint, std::int32_t counts) noexcept {
  if (joint < kJointCount) {
    drives_[joint].encoder_offset = static_cast<std::int32_t>(static_cast<std::uint32_t>(drives_[joint].encoder_offset) +
                                                              static_cast<std::uint32_t>(counts));
  }
}

void PlantHardware::freeze_encoder(std::size_t joint, bool frozen) noexcept {
  if (joint >= kJointCount) return;
  DriveState& d = drives_[joint];
  if (frozen && !d.frozen) d.frozen_counts = d.last.encoder_counts;
  d.frozen = frozen;
}

void PlantHardware::set_drive_fault(std::size_t joint, std::uint16_t bits) noexcept {
  if (joint >= kJointCount) return;
  drives_[joint].faults |= bits;
  if (bits != 0) drives_[joint].enabled = false;
}

void PlantHardware::force_current_reading(std::size_t joint, double current_A) noexcept {
  if (joint >= kJointCount) return;
  drives_[joint].current_forced = std::isfinite(current_A);
  drives_[joint].forced_current_A = current_A;
}

void PlantHardware::drop_feedback(std::size_t joint, bool dropped) noexcept {
  if (joint < kJointCount) drives_[joint].dropped = dropped;
}

void PlantHardware::set_estop(bool pressed) noexcept {
  estop_ = pressed;
  if (pressed) {
    for (auto& d : drives_) d.enabled = false;
  }
}

void PlantHardware::joint_sensor_stuck(std::size_t joint) noexcept {
  if (joint < kJointCount) joint_sensors_[joint].stuck = true;
}

void PlantHardware::joint_sensor_jump(std::size_t joint, double offset_rad) noexcept {
  if (joint < kJointCount && std::isfinite(offset_rad)) joint_sensors_[joint].jump_rad += offset_rad;
}

void PlantHardware::joint_sensor_noise_burst(std::size_t joint, double std_rad, double duration_s) noexcept {
  if (joint >= kJointCount || !std::isfinite(std_rad) || !std::isfinite(duration_s)) return;
  joint_sensors_[joint].burst_std_rad = std::fabs(std_rad);
  joint_sensors_[joint].burst_until_s = plant_->time_s() + duration_s;
}

void PlantHardware::set_external_torque(std::size_t joint, double torque_Nm) noexcept {
  if (joint >= kJointCount) return;
  tau_ext_Nm_[static_cast<Eigen::Index>(joint)] = torque_Nm;
  plant_->set_external_torque(tau_ext_Nm_);
}

}  // namespace llrr::hal
