#include "sim/plant/plant.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "sim/drive/friction.h"
#include "sim/dynamics/spd_solve.h"

namespace llrr::sim {
namespace {

// A held joint's in-band velocity decays with this time constant: long enough that bleeding
// a band-edge velocity off costs only a small part of Fs (J band / relax ~ 0.02 N m at the
// defaults), short enough that the creep it leaves (band * relax ~ 1e-4 rad) is invisible.
// Never below 5 steps, which keeps RK4 well inside its stability region.
constexpr double kRelaxTime_s = 10e-3;
constexpr double kRelaxMinSteps = 5.0;

inline void axpy(PlantState& out, const PlantState& x, double h, const PlantState& k) noexcept {
  out.q_rad = x.q_rad + h * k.q_rad;
  out.qd_rad_s = x.qd_rad_s + h * k.qd_rad_s;
  out.i_A = x.i_A + h * k.i_A;
}

}  // namespace

Plant::Plant(const RobotParams& params, const PlantOptions& options, const PlantEnvironment& environment)
    : model_(params), options_(options), env_(environment) {
  if (!(options_.dt_s > 0.0) || !std::isfinite(options_.dt_s)) {
    throw std::invalid_argument("Plant: dt_s must be a positive finite number of seconds");
  }
  for (std::size_t j = 0; j < kJointCount; ++j) {
    drive_[j] = make_drive_constants(params.drives[j]);
    resistance_ref_Ohm_[j] = drive_[j].resistance_Ohm;
    passive_inv_width_[j] = 1.0 / env_.passive[j].edge_width_rad;
    // At least one step: a catch lasts for at least the step that saw it.
    release_steps_[j] = std::max<std::int64_t>(
        1, static_cast<std::int64_t>(std::ceil(env_.spasticity[j].release_s / options_.dt_s - 1e-9)));
  }
  relax_s_ = std::max(kRelaxTime_s, kRelaxMinSteps * options_.dt_s);
  reset(PlantState{});
}

void Plant::reset(const PlantState& state, double t_s) noexcept {
  state_ = state;
  if (!options_.motors) state_.i_A.setZero();
  t0_s_ = t_s;
  t_s_ = t_s;
  steps_ = 0;
  held_mask_ = 0;
  for (std::size_t j = 0; j < kJointCount; ++j) temperature_C_[static_cast<Eigen::Index>(j)] = env_.thermal[j].initial_C;
  peak_temperature_C_ = temperature_C_;
  stop_peak_Nm_.setZero();
  spastic_ = {};
  prepare_step();
}

void Plant::set_winding_temperature_C(const Vec3& T_C) noexcept {
  temperature_C_ = T_C;
  peak_temperature_C_ = T_C;
  prepare_step();
}

void Plant::set_voltage(const Vec3& u_V) noexcept { u_V_ = u_V; }

void Plant::set_external_torque(const Vec3& tau_Nm) noexcept { tau_ext_Nm_ = tau_Nm; }

void Plant::derivative(const PlantState& x, PlantState& dx) const noexcept { derivative(x, dx, nullptr, nullptr); }

void Plant::add_end_stop_torque(const PlantState& x, Vec3& tau) const noexcept {
  if (!env_.has_end_stops) return;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto k = static_cast<Eigen::Index>(j);
    if (env_.end_stops[j].present) tau[k] += sim::end_stop_torque_Nm(env_.end_stops[j], x.q_rad[k], x.qd_rad_s[k]);
  }
}

void Plant::add_patient_torque(const PlantState& x, Vec3& tau) const noexcept {
  if (!env_.has_patient) return;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto k = static_cast<Eigen::Index>(j);
    const double qd = x.qd_rad_s[k];
    tau[k] += passive_torque_Nm(env_.passive[j], passive_inv_width_[j], x.q_rad[k], qd) +
              spastic_torque_Nm(env_.spasticity[j], spastic_[j].caught, qd) + scripted_Nm_[k] +
              assist_torque_Nm(env_.effort[j], qd);
  }
}

void Plant::derivative(const PlantState& x, PlantState& dx, Vec3* friction_Nm, std::uint8_t* held) const noexcept {
  Mat3 M;
  Vec3 tau = tau_ext_Nm_;
  add_end_stop_torque(x, tau);
  add_patient_torque(x, tau);
  if (options_.links) {
    RigidTerms r;
    model_.compute(x.q_rad, x.qd_rad_s, r);
    M = r.M;
    tau -= r.C_qd;
    if (options_.gravity) tau -= r.G;
    if (options_.rotor_inertia) {
      for (std::size_t j = 0; j < kJointCount; ++j) M(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j)) += drive_[j].rotor_kg_m2;
    }
  } else {
    M.setZero();
    for (std::size_t j = 0; j < kJointCount; ++j) M(static_cast<Eigen::Index>(j), static_cast<Eigen::Index>(j)) = drive_[j].rotor_kg_m2;
  }
  if (options_.motors) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const auto k = static_cast<Eigen::Index>(j);
      tau[k] += drive_[j].torque_Nm_A * x.i_A[k];
      dx.i_A[k] = current_rate_A_s(drive_[j], u_V_[k], x.i_A[k], x.qd_rad_s[k]);
    }
  } else {
    dx.i_A.setZero();
  }
  dx.q_rad = x.qd_rad_s;
  if (options_.friction) {
    FrictionSolution s;
    solve_with_friction(M, tau, x.qd_rad_s, model_.params().drives, model_.params().stiction_velocity_band_rad_s,
                        relax_s_, s);
    dx.qd_rad_s = s.qdd_rad_s2;
    if (friction_Nm != nullptr) *friction_Nm = s.friction_Nm;
    if (held != nullptr) *held = s.held_mask;
  } else {
    dx.qd_rad_s = solve_spd3(M, tau);
    if (friction_Nm != nullptr) friction_Nm->setZero();
    if (held != nullptr) *held = 0;
  }
}

void Plant::step() noexcept {
  const double h = options_.dt_s;
  PlantState k1, k2, k3, k4, tmp;
  // i^2 at the four stages with the RK4 weights: the heat of the step by the same quadrature.
  Vec3 i2 = state_.i_A.cwiseAbs2();
  derivative(state_, k1, nullptr, &held_mask_);
  axpy(tmp, state_, 0.5 * h, k1);
  i2 += 2.0 * tmp.i_A.cwiseAbs2();
  derivative(tmp, k2);
  axpy(tmp, state_, 0.5 * h, k2);
  i2 += 2.0 * tmp.i_A.cwiseAbs2();
  derivative(tmp, k3);
  axpy(tmp, state_, h, k3);
  i2 += tmp.i_A.cwiseAbs2();
  derivative(tmp, k4);
  const double w = h / 6.0;
  state_.q_rad += w * (k1.q_rad + 2.0 * (k2.q_rad + k3.q_rad) + k4.q_rad);
  state_.qd_rad_s += w * (k1.qd_rad_s + 2.0 * (k2.qd_rad_s + k3.qd_rad_s) + k4.qd_rad_s);
  state_.i_A += w * (k1.i_A + 2.0 * (k2.i_A + k3.i_A) + k4.i_A);
  ++steps_;
  t_s_ = t0_s_ + static_cast<double>(steps_) * h;
  finish_step(i2 / 6.0);
  prepare_step();
}

void Plant::prepare_step() noexcept {
  if (env_.has_thermal) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      drive_[j].resistance_Ohm =
          sim::winding_resistance_Ohm(env_.thermal[j], resistance_ref_Ohm_[j], temperature_C_[static_cast<Eigen::Index>(j)]);
    }
  }
  if (env_.has_patient) {
    const double t_mid = t_s_ + 0.5 * options_.dt_s;
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const EffortScript& e = env_.effort[j];
      scripted_Nm_[static_cast<Eigen::Index>(j)] = e.scripted() ? scripted_torque_Nm(e, t_mid) : 0.0;
    }
  }
}

void Plant::finish_step(const Vec3& mean_i2_A2) noexcept {
  const double h = options_.dt_s;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    const auto k = static_cast<Eigen::Index>(j);
    if (env_.has_thermal) {
      // Explicit Euler on the slow node (tau >= 1 s = 1e4 steps), with the step's mean heat.
      const double power_W = mean_i2_A2[k] * drive_[j].resistance_Ohm;
      temperature_C_[k] += h * winding_temperature_rate_K_s(env_.thermal[j], power_W, temperature_C_[k]);
      peak_temperature_C_[k] = std::max(peak_temperature_C_[k], temperature_C_[k]);
    }
    if (env_.has_end_stops && env_.end_stops[j].present) {
      const double f = std::fabs(sim::end_stop_torque_Nm(env_.end_stops[j], state_.q_rad[k], state_.qd_rad_s[k]));
      stop_peak_Nm_[k] = std::max(stop_peak_Nm_[k], f);
    }
    if (env_.has_patient && env_.spasticity[j].present) {
      update_spasticity(env_.spasticity[j], release_steps_[j], state_.qd_rad_s[k], spastic_[j]);
    }
  }
}

Vec3 Plant::winding_resistance_Ohm() const noexcept {
  return Vec3(drive_[0].resistance_Ohm, drive_[1].resistance_Ohm, drive_[2].resistance_Ohm);
}

Vec3 Plant::end_stop_torque_Nm(const PlantState& x) const noexcept {
  Vec3 tau = Vec3::Zero();
  add_end_stop_torque(x, tau);
  return tau;
}

Vec3 Plant::patient_torque_Nm(const PlantState& x) const noexcept {
  Vec3 tau = Vec3::Zero();
  add_patient_torque(x, tau);
  return tau;
}

double Plant::end_stop_energy_J(const PlantState& x) const noexcept {
  double e = 0.0;
  if (!env_.has_end_stops) return e;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (env_.end_stops[j].present) e += sim::end_stop_energy_J(env_.end_stops[j], x.q_rad[static_cast<Eigen::Index>(j)]);
  }
  return e;
}

std::uint8_t Plant::spasticity_caught_mask() const noexcept {
  std::uint8_t m = 0;
  for (std::size_t j = 0; j < kJointCount; ++j) {
    if (spastic_[j].caught) m = static_cast<std::uint8_t>(m | (1u << j));
  }
  return m;
}

std::array<std::uint32_t, kJointCount> Plant::spasticity_catch_count() const noexcept {
  return {spastic_[0].catches, spastic_[1].catches, spastic_[2].catches};
}

void Plant::advance_to(double t_s) noexcept {
  const double half = 0.5 * options_.dt_s;
  while (t_s_ < t_s - half) step();
}

Vec3 Plant::friction_torque_Nm(const PlantState& x) const noexcept {
  PlantState dx;
  Vec3 f = Vec3::Zero();
  derivative(x, dx, &f, nullptr);
  return f;
}

double Plant::mechanical_energy_J() const noexcept { return mechanical_energy_J(state_); }

double Plant::mechanical_energy_J(const PlantState& x) const noexcept {
  double e = 0.0;
  if (options_.links) {
    e += model_.kinetic_energy_J(x.q_rad, x.qd_rad_s);
    if (options_.gravity) e += model_.potential_energy_J(x.q_rad);
  }
  if (!options_.links || options_.rotor_inertia) {
    for (std::size_t j = 0; j < kJointCount; ++j) {
      const double v = x.qd_rad_s[static_cast<Eigen::Index>(j)];
      e += 0.5 * drive_[j].rotor_kg_m2 * v * v;
    }
  }
  return e;
}

}  // namespace llrr::sim
