#pragma once
// The full plant: rigid links + reflected rotor inertia + joint friction (with stiction)
// + DC motor circuits, state x = (q, qd, i) in R^9, integrated by fixed-step RK4; and, when
// given an environment (plant_environment.h), end stops, winding temperatures (integrated
// once per step beside the RK4) and the patient's passive, spastic and voluntary torques.
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "sim/drive/dc_drive.h"
#include "sim/dynamics/rigid_model.h"
#include "sim/params/plant_options.h"
#include "sim/params/robot_params.h"
#include "sim/plant/plant_environment.h"

namespace llrr::sim {

struct PlantState {
  Vec3 q_rad = Vec3::Zero();
  Vec3 qd_rad_s = Vec3::Zero();
  Vec3 i_A = Vec3::Zero();
};

class Plant {
 public:
  // `params` already hold the patient's leg when there is one (plant_robot_params()).
  Plant(const RobotParams& params, const PlantOptions& options, const PlantEnvironment& environment = {});

  // Also restarts the environment's state: winding temperatures at their initial values,
  // peaks cleared, no spastic catch; the effort script's clock is the plant's time.
  void reset(const PlantState& state, double t_s = 0.0) noexcept;
  // Terminal voltages; U = 0 means shorted terminals (back-EMF braking).
  void set_voltage(const Vec3& u_V) noexcept;
  // External joint torques, e.g. the patient's own effort (positive = +q direction); added to
  // the environment's torques.
  void set_external_torque(const Vec3& tau_Nm) noexcept;
  // Overrides the winding temperatures (tests; a motor that starts warm). Peaks follow.
  void set_winding_temperature_C(const Vec3& T_C) noexcept;

  void step() noexcept;  // one RK4 step of options().dt_s; no allocation
  void advance_to(double t_s) noexcept;  // steps until time() >= t_s - dt/2

  const PlantState& state() const noexcept { return state_; }
  double time_s() const noexcept { return t_s_; }
  const PlantOptions& options() const noexcept { return options_; }
  const RigidModel& model() const noexcept { return model_; }
  const RobotParams& params() const noexcept { return model_.params(); }

  // Time derivative of the state at (state, inputs): exposed for tests.
  void derivative(const PlantState& x, PlantState& dx) const noexcept;
  // Joint friction torque at the current state (what the last derivative used).
  Vec3 friction_torque_Nm(const PlantState& x) const noexcept;
  // Total mechanical energy of the links + rotors, J (potential energy only with gravity on,
  // zero at the base origin height).
  double mechanical_energy_J() const noexcept;
  double mechanical_energy_J(const PlantState& x) const noexcept;
  // Bit j set: joint j was held by static friction in the last derivative of step().
  std::uint8_t held_mask() const noexcept { return held_mask_; }
  // Time constant with which a held joint's residual in-band velocity is bled off.
  double stiction_relax_s() const noexcept { return relax_s_; }
  const Vec3& voltage_V() const noexcept { return u_V_; }
  const Vec3& external_torque_Nm() const noexcept { return tau_ext_Nm_; }

  const PlantEnvironment& environment() const noexcept { return env_; }
  // Largest |end-stop torque| per joint at the end of any step since reset; 0 = never touched.
  const Vec3& end_stop_peak_torque_Nm() const noexcept { return stop_peak_Nm_; }
  const Vec3& winding_temperature_C() const noexcept { return temperature_C_; }
  const Vec3& peak_winding_temperature_C() const noexcept { return peak_temperature_C_; }
  // R(T) of each winding, what the motor circuit uses in the current step.
  Vec3 winding_resistance_Ohm() const noexcept;
  // The parts of the joint torque at a state (what derivative() adds; + = +q direction).
  Vec3 end_stop_torque_Nm(const PlantState& x) const noexcept;
  Vec3 patient_torque_Nm(const PlantState& x) const noexcept;  // passive + spastic + effort
  // Elastic energy stored in the end stops' springs at a state, J.
  double end_stop_energy_J(const PlantState& x) const noexcept;
  // Bit j set: joint j's spasticity is caught; catches since reset, per joint.
  std::uint8_t spasticity_caught_mask() const noexcept;
  std::array<std::uint32_t, kJointCount> spasticity_catch_count() const noexcept;

 private:
  void derivative(const PlantState& x, PlantState& dx, Vec3* friction_Nm, std::uint8_t* held) const noexcept;
  void add_end_stop_torque(const PlantState& x, Vec3& tau) const noexcept;
  void add_patient_torque(const PlantState& x, Vec3& tau) const noexcept;
  void prepare_step() noexcept;  // per-step inputs: R(T), the scripted effort at mid-step
  void finish_step(const Vec3& mean_i2_A2) noexcept;  // thermal, spasticity, peaks

  RigidModel model_;
  PlantOptions options_;
  std::array<DriveConstants, kJointCount> drive_{};
  double relax_s_ = 0.0;
  PlantState state_;
  Vec3 u_V_ = Vec3::Zero();
  Vec3 tau_ext_Nm_ = Vec3::Zero();
  double t0_s_ = 0.0;
  std::int64_t steps_ = 0;  // time = t0 + steps * dt: no accumulated rounding
  double t_s_ = 0.0;
  std::uint8_t held_mask_ = 0;

  PlantEnvironment env_;
  std::array<double, kJointCount> resistance_ref_Ohm_{};
  std::array<double, kJointCount> passive_inv_width_{};
  std::array<std::int64_t, kJointCount> release_steps_{};
  Vec3 temperature_C_ = Vec3::Zero();
  Vec3 peak_temperature_C_ = Vec3::Zero();
  Vec3 stop_peak_Nm_ = Vec3::Zero();
  Vec3 scripted_Nm_ = Vec3::Zero();  // effort script, sampled at the current step's midpoint
  std::array<SpasticityState, kJointCount> spastic_{};
};

}  // namespace llrr::sim
