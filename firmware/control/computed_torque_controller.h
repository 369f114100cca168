#pragma once
// Computed torque (inverse dynamics) around a PD, converted to volts by the motor model:
//   tau = Mbar(q) (qdd_ref + kp e + kd e' [+ ki int e]) + C(q, qd) qd + G(q) + F
//   Mbar = M + diag(Kg^2 Im),  F = Fc tanh(qd_ref / eps) + b qd,
//   i_des = tau / (Kg Km),  U = R i_des + Ke Kg qd [+ L di_des/dt] [+ PI(i_des - i)].
#include "firmware/control/computed_torque_config.h"
#include "firmware/control/current_loop.h"
#include "firmware/control/drive_model.h"
#include "firmware/control/joint_controller.h"
#include "firmware/control/output_stage.h"
#include "sim/dynamics/rigid_model.h"
#include "sim/params/robot_params.h"

namespace llrr::firmware {

class ComputedTorqueController final : public JointController {
 public:
  ComputedTorqueController(const ComputedTorqueConfig& config, double supply_V, const llrr::sim::RobotParams& params,
                           const OutputCaps& caps = {}) noexcept;

  const char* name() const noexcept override { return "computed-torque"; }
  void reset(const JointState& state) noexcept override;
  ControlOutput update(const JointState& state, const Reference& ref, double dt_s) noexcept override;

  // The joint torque and motor current of the last update (for telemetry and tests).
  const Vec3& torque_Nm() const noexcept { return tau_Nm_; }
  const Vec3& current_des_A() const noexcept { return i_des_A_; }
  const ComputedTorqueConfig& config() const noexcept { return config_; }
  const DriveModel& drive() const noexcept { return drive_; }

 private:
  ComputedTorqueConfig config_;
  OutputStage stage_;
  llrr::sim::RigidModel model_;
  DriveModel drive_;
  Vec3 kp_, kd_, ki_, i_limit_;
  CurrentLoop current_loop_;
  Vec3 integrator_ = Vec3::Zero();
  Vec3 tau_Nm_ = Vec3::Zero();
  Vec3 i_des_A_ = Vec3::Zero();
  Vec3 i_des_prev_A_ = Vec3::Zero();
  bool have_prev_ = false;
};

}  // namespace llrr::firmware
