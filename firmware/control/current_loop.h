#pragma once
// Optional PI on the motor current, around the model's voltage feedforward:
//   U = R i_des + Ke Kg qd + kp (i_des - i) + I,   I' = ki (i_des - i)
// with conditional integration (frozen while the output is saturated in the direction the
// error pushes) and a clamp |I| <= limit. It corrects R / Ke errors and the L di/dt lag; at
// 1 kHz its bandwidth must stay well below the sampling rate (the electrical pole R/L is at
// 73 Hz), hence the low default gains. Header-only, real-time safe.
#include <algorithm>

#include "firmware/control/control_types.h"

namespace llrr::firmware {

class CurrentLoop {
 public:
  void configure(const Vec3& kp_V_A, const Vec3& ki_V_A_s, const Vec3& limit_V) noexcept {
    kp_ = kp_V_A;
    ki_ = ki_V_A_s;
    limit_ = limit_V;
  }
  void reset() noexcept { integrator_V_.setZero(); }
  // The correction voltage to add to the feedforward (before saturation).
  Vec3 correction_V(const Vec3& i_des_A, const Vec3& i_meas_A) const noexcept {
    return kp_.cwiseProduct(i_des_A - i_meas_A) + integrator_V_;
  }
  // After saturation: integrate unless that would deepen a saturation.
  void integrate(const Vec3& i_des_A, const Vec3& i_meas_A, const ControlOutput& out, const Vec3& u_unsat_V,
                 double dt_s) noexcept {
    for (int j = 0; j < 3; ++j) {
      const double err = i_des_A[j] - i_meas_A[j];
      const bool deepens = out.saturated[static_cast<std::size_t>(j)] && err * u_unsat_V[j] > 0.0;
      if (deepens) continue;
      integrator_V_[j] = std::clamp(integrator_V_[j] + dt_s * ki_[j] * err, -limit_[j], limit_[j]);
    }
  }
  const Vec3& integrator_V() const noexcept { return integrator_V_; }

 private:
  Vec3 kp_ = Vec3::Zero();
  Vec3 ki_ = Vec3::Zero();
  Vec3 limit_ = Vec3::Zero();
  Vec3 integrator_V_ = Vec3::Zero();
};

}  // namespace llrr::firmware
