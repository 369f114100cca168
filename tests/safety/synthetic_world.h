#pragma once
// A synthetic robot for the supervisor's unit tests: kinematic joints moving at a set
// velocity, drives that follow the enable bits one cycle later (sticky fault bits cleared by a
// falling then rising enable, like the real drives), raw encoder counts derived from the
// true angle. No physics: what the supervisor sees is exactly what a test scripts.
#include <array>
#include <cmath>
#include <cstdint>

#include "firmware/estimation/joint_sensor_estimator.h"
#include "firmware/safety/supervisor.h"
#include "hal/types.h"
#include "hal/angle_counts.h"

namespace llrr::firmware::test {

inline constexpr hal::TimeNs kPeriod_ns = 1'000'000;  // 1 kHz
inline constexpr double kPeriod_s = 1e-3;
// 4096 counts per motor revolution through a 19:1 gearbox.
inline constexpr double kCountsPerRad = hal::encoder_counts_per_joint_rad(4096.0, 19.0);

// The drive train of sim::DriveParams' defaults.
inline MotorModel test_motor() {
  MotorModel m;
  m.resistance_Ohm = 1.2;
  m.inductance_H = 0.0026;
  m.back_emf_V_s = 0.287;
  m.gear_ratio = 19.0;
  return m;
}

inline JointGeometry test_geometry(bool with_motor_model = true) {
  JointGeometry g;
  g.counts_per_joint_rad = {kCountsPerRad, kCountsPerRad, kCountsPerRad};
  if (with_motor_model) g.motors = {test_motor(), test_motor(), test_motor()};
  return g;
}

struct SyntheticWorld {
  Supervisor sup;
  SafetyLimits limits{};

  // Truth.
  Vec3 q_rad = Vec3::Zero();
  Vec3 qd_rad_s = Vec3::Zero();
  // What the estimator reports; by default the truth.
  bool estimate_is_truth = true;
  JointState estimate{};
  // The reference; by default follows the truth exactly (zero tracking error).
  bool reference_is_truth = true;
  Reference reference{};
  ControlOutput output{};
  // The output voltage is what the motor physically needs, U = R i + Ke Kg qd (currents held
  // constant), so the back-EMF tells the true motion. Off: `output` is sent as set.
  bool motor_physics = true;

  // Drives and sensors.
  std::array<std::int32_t, 3> count_offset{};
  std::array<bool, 3> frozen{};
  std::array<std::int32_t, 3> frozen_counts{};
  std::array<bool, 3> dropped{};
  std::array<float, 3> current_A{};
  std::array<std::uint16_t, 3> drive_faults{};  // sticky, like the drive
  std::array<bool, 3> drive_refuses_enable{};
  std::array<bool, 3> drive_ignores_disable{};  // stays enabled once enabled, whatever the bit says
  std::array<bool, 3> drive_enabled{};
  std::array<bool, 3> enable_was_low{true, true, true};
  bool estop = false;
  bool estop_input = false;
  std::uint32_t link_errors = 0;
  std::uint8_t link_faults = 0;  // hal::link_fault bits the backend would report
  int consecutive_overruns = 0;
  bool stop_finished = false;
  double guidance = 1.0;  // SupervisorInput::guidance

  hal::TimeNs now_ns = 0;
  long cycle = 0;
  hal::Feedback fb{};
  std::array<hal::TimeNs, 3> last_sample_ns{};
  SupervisorVerdict verdict{};

  explicit SyntheticWorld(const SafetyLimits& l = SafetyLimits{}, bool with_motor_model = true,
                          const JointSensorGeometry& joint_sensors = JointSensorGeometry{})
      : limits(l), js(joint_sensors) {
    JointGeometry g = test_geometry(with_motor_model);
    g.joint_sensors = joint_sensors;
    configured = sup.configure(limits, g);
    js_estimator.configure(joint_sensors);
  }
  // The joint state from the joint sensors alone, as the loop feeds it (SupervisorInput).
  JointSensorEstimator js_estimator{};

  // Joint-side sensors (when js.present): joint j samples when cycle % 5 == j, raw from the
  // true angle (+ js_offset_rad) by the sensor's formula; stuck holds the last raw reading.
  JointSensorGeometry js{};
  std::array<double, 3> js_offset_rad{};
  std::array<bool, 3> js_stuck{};
  std::array<bool, 3> js_not_ok{};
  std::array<bool, 3> js_silent{};
  bool configured = false;

  std::int32_t true_counts(std::size_t j) const {
    return static_cast<std::int32_t>(std::lround(q_rad[static_cast<Eigen::Index>(j)] * kCountsPerRad));
  }

  void freeze(std::size_t j) {
    frozen[j] = true;
    frozen_counts[j] = fb.joints[j].encoder_counts;
  }

  // One cycle: the world moves, the drives report, the supervisor decides.
  SupervisorVerdict step() {
    ++cycle;
    now_ns += kPeriod_ns;
    q_rad += qd_rad_s * kPeriod_s;
    for (std::size_t j = 0; j < 3; ++j) {
      hal::JointFeedback& f = fb.joints[j];
      if (!dropped[j]) {
        const std::int32_t counts = static_cast<std::int32_t>(
            static_cast<std::uint32_t>(true_counts(j)) + static_cast<std::uint32_t>(count_offset[j]));
        f.encoder_counts = frozen[j] ? frozen_counts[j] : counts;
        f.current_A = current_A[j];
        f.sample_time_ns = now_ns;
        f.fresh = true;
        last_sample_ns[j] = now_ns;
      } else {
        f.fresh = false;
      }
      std::uint16_t st = hal::status::kReady;
      if (drive_enabled[j]) st = static_cast<std::uint16_t>(st | hal::status::kEnabled);
      if (drive_faults[j] != 0) st = static_cast<std::uint16_t>(st | hal::status::kFault);
      f.status = st;
      f.faults = drive_faults[j];
      f.joint_sensor_fresh = false;
      if (js.present && cycle % 5 == static_cast<long>(j) && !js_silent[j]) {
        if (!js_stuck[j]) f.joint_sensor_raw = joint_sensor_raw(js.joints[j], q_rad[static_cast<Eigen::Index>(j)] + js_offset_rad[j]);
        f.joint_sensor_ok = !js_not_ok[j];
        f.joint_sensor_fresh = true;
        f.joint_sensor_time_ns = now_ns;
      }
    }
    fb.estop_pressed = estop;
    fb.link_errors = link_errors;
    fb.link_faults = link_faults;

    SupervisorInput in;
    in.now_ns = now_ns;
    in.feedback = &fb;
    js_estimator.update(fb, now_ns);
    for (std::size_t j = 0; j < 3; ++j) {
      in.joint_sensor_q_rad[static_cast<Eigen::Index>(j)] = js_estimator.q_rad(j);
      in.joint_sensor_qd_rad_s[static_cast<Eigen::Index>(j)] = js_estimator.qd_rad_s(j);
    }
    if (estimate_is_truth) {
      in.state.q_rad = q_rad;
      in.state.qd_rad_s = qd_rad_s;
      for (Eigen::Index j = 0; j < 3; ++j) {
        in.state.current_A[j] = static_cast<double>(current_A[static_cast<std::size_t>(j)]);
      }
    } else {
      in.state = estimate;
    }
    if (reference_is_truth) {
      in.reference.q_rad = q_rad;
      in.reference.qd_rad_s = qd_rad_s;
    } else {
      in.reference = reference;
    }
    if (motor_physics) {
      const MotorModel m = test_motor();
      for (Eigen::Index j = 0; j < 3; ++j) {
        output.voltage_V[j] = m.resistance_Ohm * static_cast<double>(current_A[static_cast<std::size_t>(j)]) +
                              m.back_emf_V_s * m.gear_ratio * qd_rad_s[j];
      }
    }
    in.output = output;
    in.consecutive_overruns = consecutive_overruns;
    in.estop = estop_input;
    in.stop_finished = stop_finished;
    in.guidance = guidance;
    verdict = sup.update(in);

    // The drives act on the enable bits from the next cycle on.
    for (std::size_t j = 0; j < 3; ++j) {
      const bool want = verdict.drives_enabled && verdict.joint_enabled[j];
      if (!want) {
        drive_enabled[j] = drive_enabled[j] && drive_ignores_disable[j];
        enable_was_low[j] = true;
      } else {
        if (enable_was_low[j]) {
          drive_faults[j] = 0;  // a rising enable clears the sticky bits
          enable_was_low[j] = false;
        }
        drive_enabled[j] = !drive_refuses_enable[j] && drive_faults[j] == 0;
      }
    }
    return verdict;
  }

  void steps(int n) {
    for (int i = 0; i < n; ++i) step();
  }

  // DISABLED -> ENABLED through the enable sequence; returns success.
  bool enable() {
    step();  // the supervisor must have seen feedback before it accepts an enable
    if (!sup.request_enable()) return false;
    for (int i = 0; i < 20 && sup.state() != SafetyState::kEnabled; ++i) step();
    if (sup.state() != SafetyState::kEnabled) return false;
    step();  // first cycle in ENABLED passes no output; be past it
    return verdict.output_allowed;
  }

  bool run() { return enable() && sup.request_run() && step().output_allowed; }

  // Steps until the supervisor reports a new fault; returns the cycles taken (1 = the next
  // step), or -1 after max_cycles.
  int cycles_until_fault(int max_cycles) {
    for (int i = 1; i <= max_cycles; ++i) {
      if (step().new_fault) return i;
    }
    return -1;
  }
};

}  // namespace llrr::firmware::test
