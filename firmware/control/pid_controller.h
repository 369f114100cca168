#pragma once
// Independent joint PID with reference feedforward:
//   u = kp e + I + D + kv qd_ref + ka qdd_ref,  e = q_ref - q,
//   I' = ki e + kt (sat(u) - u),  |I| <= integrator_limit_V   (back-calculation + clamp),
//   D = kd (qd_ref - qd) or -kd qd, optionally low-passed,
// output limited by the output stage (supply, torque caps: output_stage.h). Knows nothing of
// the model: gravity is left to the integrator.
#include "firmware/control/joint_controller.h"
#include "firmware/control/output_stage.h"
#include "firmware/control/pid_config.h"

namespace llrr::firmware {

class PidController final : public JointController {
 public:
  PidController(const PidConfig& config, double supply_V) noexcept;
  // With the board's caps: `stage` carries the supply, the torque caps and the drive model.
  PidController(const PidConfig& config, const OutputStage& stage) noexcept;

  const char* name() const noexcept override { return "pid"; }
  void reset(const JointState& state) noexcept override;
  ControlOutput update(const JointState& state, const Reference& ref, double dt_s) noexcept override;

  const Vec3& integrator_V() const noexcept { return integrator_V_; }
  const PidConfig& config() const noexcept { return config_; }
  double supply_V() const noexcept { return stage_.supply_V(); }

 private:
  PidConfig config_;
  OutputStage stage_;
  Vec3 kp_, ki_, kd_, kv_, ka_, i_limit_;
  Vec3 integrator_V_ = Vec3::Zero();
  Vec3 d_filtered_V_ = Vec3::Zero();
};

}  // namespace llrr::firmware
