#pragma once
// The full plant: rigid links + reflected rotor inertia + joint friction (with stiction)
// + DC motor circuits, state x = (q, qd, i) in R^9, integrated by fixed-step RK4.
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "sim/drive/dc_drive.h"
#include "sim/dynamics/rigid_model.h"
#include "sim/params/robot_params.h"

namespace llrr::sim {

// Which parts of the model are active. The paper's scenarios switch these.
// links=false: three independent bare drives, M = diag(Kg^2 Im) whatever rotor_inertia says
// (a bare drive without its rotor has no inertia at all).
struct PlantOptions {
  bool links = true;          // rigid-body chain (M, C, G); false: three independent bare drives
  bool gravity = true;        // G(q) (only with links)
  bool rotor_inertia = true;  // Kg^2 Im added to the diagonal
  bool friction = true;       // Coulomb + viscous + stiction
  bool motors = true;         // motor circuits; false: i is held at 0 and no motor torque
  double dt_s = 1e-4;         // RK4 step
};

struct PlantState {
  Vec3 q_rad = Vec3::Zero();
  Vec3 qd_rad_s = Vec3::Zero();
  Vec3 i_A = Vec3::Zero();
};

class Plant {
 public:
  Plant(const RobotParams& params, const PlantOptions& options);

  void reset(const PlantState& state, double t_s = 0.0) noexcept;
  // Terminal voltages; U = 0 means shorted terminals (back-EMF braking).
  void set_voltage(const Vec3& u_V) noexcept;
  // External joint torques, e.g. the patient's own effort (positive = +q direction).
  void set_external_torque(const Vec3& tau_Nm) noexcept;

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

 private:
  void derivative(const PlantState& x, PlantState& dx, Vec3* friction_Nm, std::uint8_t* held) const noexcept;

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
};

}  // namespace llrr::sim
