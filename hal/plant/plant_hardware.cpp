#include "hal/plant/plant_hardware.h"

#include <algorithm>
#include <cmath>

namespace llrr::hal {

PlantHardware::PlantHardware(const PlantHardwareConfig& config)
    : config_(config), plant_(std::make_unique<sim::Plant>(config.robot, config.options)), noise_(config.noise_seed) {
  for (std::size_t j = 0; j < kJointCount; ++j) config_.encoders[j].gear_ratio = config_.robot.drives[j].gear_ratio;
  start();
}

bool PlantHardware::start() {
  sim::PlantState s;
  s.q_rad = config_.initial_q_rad;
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
        static_cast<std::uint32_t>(plant::encoder_counts(config_.encoders[j], x.q_rad[e])) +
        static_cast<std::uint32_t>(d.encoder_offset));
    f.encoder_counts = d.frozen ? d.frozen_counts : counts;
    double i = x.i_A[e];
    if (config_.current_noise_A > 0.0) i += config_.current_noise_A * noise_.gaussian();
    if (d.current_forced) i = d.forced_current_A;
    f.current_A = plant::quantize_current(i, config_.current_resolution_A);
    f.faults = d.faults;
    f.status = static_cast<std::uint16_t>((estop_ ? 0u : status::kReady) | (d.enabled ? status::kEnabled : 0u) |
                                          (d.faults != 0 ? status::kFault : 0u));
    f.sample_time_ns = now;
    f.fresh = true;
    d.last = f;
    out.joints[j] = f;
  }
  out.estop_pressed = estop_;
  out.link_errors = 0;
  return IoStatus::kOk;
}

IoStatus PlantHardware::write(TimeNs now, TimeNs /*deadline*/, const Command& cmd) noexcept {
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

void PlantHardware::set_external_torque(std::size_t joint, double torque_Nm) noexcept {
  if (joint >= kJointCount) return;
  tau_ext_Nm_[static_cast<Eigen::Index>(joint)] = torque_Nm;
  plant_->set_external_torque(tau_ext_Nm_);
}

}  // namespace llrr::hal
