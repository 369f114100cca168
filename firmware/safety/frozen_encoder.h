#pragma once
// Frozen-encoder detection for one joint. Unchanged counts alone cannot tell a dead encoder
// from a joint that really stands still against a moving reference (stiction, a patient
// holding it, a contracture). The motor itself can: over a window,
//   integral(U - R i) dt - L (i_end - i_start) = Ke Kg (q_end - q_start),
// so the back-EMF says how far the joint really moved while the counts did not change.
// Frozen = counts within one count of the window's first (unchanged, or a +-1 dither between two
// adjacent counts) on `cycles` consecutive fresh samples while |qd_ref| is clearly nonzero AND
// (when a motor model is given) the back-EMF shows more than min_motion_rad.
#include <cstdint>

namespace llrr::firmware {

// Motor side, as sim::DriveParams. Any non-positive field disables the back-EMF cross-check
// (then unchanged counts alone decide, and a standing joint reads as frozen).
struct MotorModel {
  double resistance_Ohm = 0.0;
  double inductance_H = 0.0;
  double back_emf_V_s = 0.0;  // V per rad/s of the rotor
  double gear_ratio = 0.0;    // rotor rad per joint rad
  bool valid() const noexcept {
    return resistance_Ohm > 0.0 && inductance_H >= 0.0 && back_emf_V_s > 0.0 && gear_ratio > 0.0;
  }
};

class FrozenEncoderDetector {
 public:
  struct Settings {
    int cycles = 20;
    double min_ref_speed_rad_s = 0.05;
    double min_motion_rad = 0.005;
  };

  // Non-real-time.
  void configure(const Settings& s, const MotorModel& m) noexcept {
    settings_ = s;
    motor_ = m;
    reset();
  }
  // Real-time: forget the window (call whenever the drive is not powered and following).
  void reset() noexcept {
    have_counts_ = false;
    cycles_ = 0;
    integral_V_s_ = 0.0;
  }
  // Real-time, once per cycle while armed. applied_V: the terminal voltage over the period that
  // just ended (model sign), NaN when unknown (bridge not known to be on); current_A: the
  // measured motor current (model sign); dt_s: that period.
  void update(bool fresh, std::int32_t counts, double ref_speed_rad_s, double current_A,
              double applied_V, double dt_s) noexcept;

  bool frozen() const noexcept;
  int unchanged_cycles() const noexcept { return cycles_; }
  // Joint travel the back-EMF shows since the counts last changed (0 without a motor model).
  double back_emf_motion_rad() const noexcept;
  bool cross_checked() const noexcept { return motor_.valid(); }

 private:
  void restart(std::int32_t counts, double current_A) noexcept;

  Settings settings_{};
  MotorModel motor_{};
  bool have_counts_ = false;
  std::int32_t counts_ = 0;
  int cycles_ = 0;
  double integral_V_s_ = 0.0;  // of U - R i since the window began
  double i_start_A_ = 0.0;
  double i_prev_A_ = 0.0;
};

}  // namespace llrr::firmware
