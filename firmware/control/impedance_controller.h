#pragma once
// Impedance control with a guidance level g in [0, 1] (from 0..100 %):
//   tau = G(q) + Fc' tanh(qd / eps) + b' qd + g (K (q_ref - q) + D (qd_ref - qd) + Mbar qdd_ref)
//   U = R tau / (Kg Km) + c_emf Ke Kg qd
// g = 0: transparent (only the robot's weight and friction are compensated: the patient
// moves freely); g = 1: full stiffness K and damping D pull towards the reference.
// No integrator: nothing can wind up; saturation is clamped and flagged.
#include "firmware/control/drive_model.h"
#include "firmware/control/guidance_ramp.h"
#include "firmware/control/impedance_config.h"
#include "firmware/control/joint_controller.h"
#include "firmware/control/output_stage.h"
#include "sim/dynamics/rigid_model.h"
#include "sim/params/robot_params.h"

namespace llrr::firmware {

class ImpedanceController final : public JointController {
 public:
  ImpedanceController(const ImpedanceConfig& config, double supply_V, const llrr::sim::RobotParams& params,
                      const OutputCaps& caps = {}) noexcept;

  const char* name() const noexcept override { return "impedance"; }
  // Real-time. Keeps the guidance level: resetting a controller must not change how stiff
  // the robot feels.
  void reset(const JointState& state) noexcept override;
  ControlOutput update(const JointState& state, const Reference& ref, double dt_s) noexcept override;

  // Real-time: new guidance target in percent, clamped to [0, 100] (non-finite ignored);
  // the level used moves there at guidance_rate_percent_s.
  void set_guidance(double percent) noexcept { guidance_.set_target(percent); }
  double guidance_percent() const noexcept { return guidance_.value_percent(); }
  double guidance_target_percent() const noexcept { return guidance_.target_percent(); }
  void lead_fully() noexcept override { set_guidance(100.0); }
  double guidance_fraction() const noexcept override { return guidance_.value_percent() / 100.0; }

  const Vec3& torque_Nm() const noexcept { return tau_Nm_; }
  const ImpedanceConfig& config() const noexcept { return config_; }
  const DriveModel& drive() const noexcept { return drive_; }

 private:
  ImpedanceConfig config_;
  OutputStage stage_;
  llrr::sim::RigidModel model_;
  DriveModel drive_;
  Vec3 k_, d_;
  GuidanceRamp guidance_;
  Vec3 tau_Nm_ = Vec3::Zero();
};

}  // namespace llrr::firmware
