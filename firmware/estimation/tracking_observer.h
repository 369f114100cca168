#pragma once
// Second-order tracking observer (the PLL-style loop used by motor drives): it tracks the
// measured angle with a model "angle integrates velocity" and corrects with the innovation
//   e = q_meas - q_hat,  q_hat' = w_hat + kp e,  w_hat' = ki e,
//   kp = 2 zeta wn, ki = wn^2.
// Why this and not a filtered difference: it is a type-2 loop, so a constant speed is
// tracked with zero steady error in both angle and velocity (a low-passed difference also
// converges, but its phase is worse for the same noise); the velocity response to the true
// velocity is the low-pass wn^2 / (s^2 + 2 zeta wn s + wn^2), with a low-frequency delay of
// 2 zeta / wn (6.4 ms at 50 Hz, zeta = 1); a missing sample is simply a prediction step.
// Quantisation: a bounded position error |n| <= delta/2 reaches w_hat through
// wn^2 s / (s + wn)^2 (zeta = 1), whose impulse response has L1 norm 2 wn / e, so the
// velocity ripple is bounded by delta wn / e (7.4e-3 rad/s for delta = 2 pi / (4096 * 19)
// at 50 Hz). See README.md.
// Header-only, real-time safe.
namespace llrr::firmware {

class TrackingObserver {
 public:
  void configure(double bandwidth_Hz, double damping) noexcept {
    const double wn = 2.0 * 3.14159265358979323846 * bandwidth_Hz;
    kp_ = 2.0 * damping * wn;
    ki_ = wn * wn;
  }
  void reset(double q_rad, double qd_rad_s = 0.0) noexcept {
    q_rad_ = q_rad;
    qd_rad_s_ = qd_rad_s;
  }
  // Real-time: one period with a fresh measurement. Prediction first, then the correction
  // with the innovation, so the angle estimate is the posterior at the sample time.
  void update(double q_meas_rad, double dt_s) noexcept {
    q_rad_ += qd_rad_s_ * dt_s;
    const double e = q_meas_rad - q_rad_;
    q_rad_ += kp_ * dt_s * e;
    qd_rad_s_ += ki_ * dt_s * e;
  }
  // Real-time: one period without a measurement: constant-velocity prediction.
  void predict(double dt_s) noexcept { q_rad_ += qd_rad_s_ * dt_s; }

  double q_rad() const noexcept { return q_rad_; }
  double qd_rad_s() const noexcept { return qd_rad_s_; }
  double kp() const noexcept { return kp_; }
  double ki() const noexcept { return ki_; }

 private:
  double kp_ = 0.0;
  double ki_ = 0.0;
  double q_rad_ = 0.0;
  double qd_rad_s_ = 0.0;
};

}  // namespace llrr::firmware
