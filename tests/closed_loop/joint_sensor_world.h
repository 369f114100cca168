#pragma once
// A harder world around the plant backend, for the referencing and cross-check tests until
// the plant itself has them: incremental motor encoders (the drive's counter starts at an
// arbitrary value wherever the joint is) and a joint-side absolute sensor per joint, sampled
// every 5 ms, staggered hip +0, knee +1, ankle +2 ms, as on the bus. Its raw reading follows
// the plant's TRUE angle by the formula of the shared HAL decision, written out here on its own
// (not the firmware's conversion):
//   raw = zero + direction * round(q * 2^bits / 2 pi), wrapped to [0, 2^bits).
// Fault modes for the tests: a stuck sensor, an offset jump, a not-ok flag, silence, and a
// slipping gear (the motor-side counts drift while the joint, and so its sensor, stays).
// Each fault notes the first sample that shows it (the reported angle off the truth by more
// than `shows_rad`), the reference point of the "detected within 5 cycles" figures, and the
// first one off by more than `possible_rad`, before which a detection would be a false trip.
#include <array>
#include <cmath>
#include <cstdint>
#include <memory>
#include <numbers>
#include <optional>

#include "firmware/config/board_config.h"
#include "hal/plant/plant_hardware.h"
#include "hal/robot_hardware.h"
#include "hal/angle_counts.h"

namespace llrr::firmware::test {

// The board edit that goes with this world: joint sensors of 14 bits with mid-scale at the
// middle of each hard range, incremental encoders.
inline void give_joint_sensors(BoardConfig& b, double tolerance_deg = 1.0) {
  JointSensorBoardConfig s;
  for (std::size_t j = 0; j < 3; ++j) {
    const double mid = 0.5 * (b.limits.joints[j].hard_min_rad + b.limits.joints[j].hard_max_rad);
    s.zero_offset_counts[j] = static_cast<std::int32_t>(8192 - std::lround(mid * hal::counts_per_rad(16384.0)));
  }
  // The knee's sensor is mounted the other way round with its zero left as for the others, so
  // its raw reading wraps inside the knee's range: the conversion must still give one angle.
  s.direction = {1, -1, 1};
  s.backlash_rad = 0.3 * std::numbers::pi / 180.0;
  s.tolerance_rad = tolerance_deg * std::numbers::pi / 180.0;
  b.joint_sensors = s;
  b.encoders.absolute = false;
}

class JointSensorWorld final : public hal::RobotHardware {
 public:
  static constexpr hal::TimeNs kSamplePeriod_ns = 5'000'000;

  // `start_counts`: what each drive's counter reads at power-up.
  JointSensorWorld(std::unique_ptr<hal::RobotHardware> inner, const BoardConfig& board,
                   std::array<std::int32_t, 3> start_counts)
      : inner_(std::move(inner)), plant_(dynamic_cast<hal::PlantHardware*>(inner_.get())), sensors_(*board.joint_sensors),
        counts_per_rad_(hal::encoder_counts_per_joint_rad(static_cast<double>(board.encoders.counts_per_motor_rev),
                                                          board.robot.drives[0].gear_ratio)),
        start_counts_(start_counts) {}

  bool start() override { return inner_->start(); }
  void stop() override { inner_->stop(); }
  const char* name() const noexcept override { return "plant+joint-sensors"; }
  const char* error() const noexcept override { return inner_->error(); }
  hal::IoStatus write(hal::TimeNs now, hal::TimeNs deadline, const hal::Command& cmd) noexcept override {
    return inner_->write(now, deadline, cmd);
  }

  hal::IoStatus read(hal::TimeNs now, hal::Feedback& out) noexcept override {
    const hal::IoStatus st = inner_->read(now, out);
    if (!have_epoch_) {
      have_epoch_ = true;
      epoch_ns_ = now;
      // The counter reads start_counts here, whatever the plant's absolute count is.
      for (std::size_t j = 0; j < 3; ++j) {
        offset_[j] = static_cast<std::uint32_t>(start_counts_[j]) - static_cast<std::uint32_t>(out.joints[j].encoder_counts);
      }
    }
    const double t_s = 1e-9 * static_cast<double>(now - epoch_ns_);
    for (std::size_t j = 0; j < 3; ++j) {
      hal::JointFeedback& f = out.joints[j];
      if (slip_from_s_[j] && t_s > *slip_from_s_[j]) {
        slip_rad_[j] = slip_rad_s_[j] * (t_s - *slip_from_s_[j]);
      }
      const auto slip_counts = static_cast<std::int64_t>(std::llround(slip_rad_[j] * counts_per_rad_));
      f.encoder_counts = static_cast<std::int32_t>(static_cast<std::uint32_t>(f.encoder_counts) + offset_[j] +
                                                   static_cast<std::uint32_t>(static_cast<std::uint64_t>(slip_counts)));
      const double q = true_q(j);
      const hal::TimeNs phase = static_cast<hal::TimeNs>(j) * 1'000'000;
      const hal::TimeNs since = now - epoch_ns_ - phase;
      const bool due = since >= 0 && since / kSamplePeriod_ns != last_sample_index_[j];
      f.joint_sensor_fresh = false;
      if (due && !silent_[j]) {
        last_sample_index_[j] = since / kSamplePeriod_ns;
        std::uint16_t raw = raw_of(j, q + jump_rad_[j]);
        if (stuck_[j]) {
          raw = stuck_raw_[j];
        } else {
          stuck_raw_[j] = raw;
        }
        last_raw_[j] = raw;
        f.joint_sensor_raw = raw;
        f.joint_sensor_ok = !not_ok_[j];
        f.joint_sensor_fresh = true;
        f.joint_sensor_time_ns = now;
        // What the sample says against the truth (motor side included: a slip shows as the
        // motor-derived angle leaving the joint sensor's).
        const double shown = std::fabs(angle_of(j, raw) - q) + std::fabs(slip_rad_[j]);
        if (!first_showing_s_[j] && fault_active_[j] && shown > shows_rad) first_showing_s_[j] = t_s;
        if (!first_possible_s_[j] && fault_active_[j] && shown > possible_rad) first_possible_s_[j] = t_s;
        ++samples_[j];
      } else {
        f.joint_sensor_raw = last_raw_[j];
      }
    }
    return st;
  }

  // --- faults (from the loop thread, between cycles) ---
  void stick(std::size_t j) { stuck_[j] = true, fault_active_[j] = true; }
  void jump(std::size_t j, double rad) { jump_rad_[j] = rad, fault_active_[j] = true; }
  void report_not_ok(std::size_t j, bool v) { not_ok_[j] = v; }
  void silence(std::size_t j, bool v) { silent_[j] = v; }
  void slip(std::size_t j, double rad_s, double from_s) { slip_rad_s_[j] = rad_s, slip_from_s_[j] = from_s, fault_active_[j] = true; }

  // The first joint-sensor sample (world time, s) whose reading is off the truth by more than
  // shows_rad since a fault was set; none yet: nullopt.
  std::optional<double> first_showing_s(std::size_t j) const { return first_showing_s_[j]; }
  double shows_rad = 0.0;
  // ...and the first whose reading is off by more than possible_rad: no detection can be
  // right before it (a detection then would be a false trip).
  std::optional<double> first_possible_s(std::size_t j) const { return first_possible_s_[j]; }
  double possible_rad = 0.0;
  double true_q(std::size_t j) const { return plant_->plant().state().q_rad[static_cast<Eigen::Index>(j)]; }
  hal::PlantHardware& plant() { return *plant_; }
  long samples(std::size_t j) const { return samples_[j]; }
  double world_time_s(hal::TimeNs now) const { return 1e-9 * static_cast<double>(now - epoch_ns_); }

  std::uint16_t raw_of(std::size_t j, double q_rad) const {
    const std::int64_t n = std::int64_t{1} << sensors_.bits[j];
    const auto c = static_cast<std::int64_t>(std::llround(q_rad * hal::counts_per_rad(static_cast<double>(n))));
    const std::int64_t raw = ((sensors_.zero_offset_counts[j] + sensors_.direction[j] * c) % n + n) % n;
    return static_cast<std::uint16_t>(raw);
  }
  // The nearest angle to the truth that reads `raw` (for the "shows" bookkeeping only).
  double angle_of(std::size_t j, std::uint16_t raw) const {
    const double n = static_cast<double>(std::int64_t{1} << sensors_.bits[j]);
    double q = sensors_.direction[j] * (static_cast<double>(raw) - sensors_.zero_offset_counts[j]) * hal::rad_per_count(n);
    const double truth = true_q(j);
    while (q - truth > std::numbers::pi) q -= 2.0 * std::numbers::pi;
    while (q - truth < -std::numbers::pi) q += 2.0 * std::numbers::pi;
    return q;
  }

 private:
  std::unique_ptr<hal::RobotHardware> inner_;
  hal::PlantHardware* plant_;
  JointSensorBoardConfig sensors_;
  double counts_per_rad_;
  std::array<std::int32_t, 3> start_counts_;
  std::array<std::uint32_t, 3> offset_{};
  bool have_epoch_ = false;
  hal::TimeNs epoch_ns_ = 0;
  std::array<std::int64_t, 3> last_sample_index_{-1, -1, -1};
  std::array<std::uint16_t, 3> last_raw_{};
  std::array<std::uint16_t, 3> stuck_raw_{};
  std::array<bool, 3> stuck_{}, not_ok_{}, silent_{}, fault_active_{};
  std::array<double, 3> jump_rad_{}, slip_rad_{}, slip_rad_s_{};
  std::array<std::optional<double>, 3> slip_from_s_{};
  std::array<std::optional<double>, 3> first_showing_s_{};
  std::array<std::optional<double>, 3> first_possible_s_{};
  std::array<long, 3> samples_{};
};

}  // namespace llrr::firmware::test
