#pragma once
// The in-process plant backend: hal::RobotHardware over sim::Plant, in lockstep with the
// caller's clock. read(now) integrates the plant up to `now` (RK4 at the plant's own step),
// then samples it the way the real drives would: quantised motor-side encoder counts, a
// current sensor of finite resolution with optional seeded noise, and status/fault bits.
// write() latches duty and enable, applied from then until the next read.
//
// The simulated drive (what the real H-bridge drive does, so firmware sees the same thing):
//  - kReady | kMotorPower while powered; the e-stop opens the safe-torque-off input and cuts
//    motor power: kSafeTorqueOff set, kReady, kMotorPower and kEnabled cleared.
//  - enable held for enable_delay -> kEnabled; releasing enable disables at once.
//  - disabled bridge (released, faulted or e-stopped): dynamic braking by default, i.e. the
//    windings are shorted (U = 0) and the back-EMF brakes the joint; or, with
//    brake_when_disabled = false, all switches open: the motor floats, current decays with
//    L/R and there is no braking torque at all.
//  - faults are sticky: kFault + fault bits, bridge off, until enable is released and raised.
//  - its own overcurrent trip (hardware protection, independent of the firmware's limit).
//  - a command watchdog, as the real drives have (hal/can_protocol/PROTOCOL.md): no write for
//    command_timeout_ns while a drive's enable is requested -> that drive latches
//    drive_fault::kCommandTimeout at the timeout's instant and its bridge goes off (brakes).
// Fault-injection and patient hooks are plain setters, safe to call between cycles from the
// loop's thread (not thread-safe).
//
// With a world (PlantHardwareConfig::world, sim/world/world.h) the plant is that world, not
// the board's model: its robot with the patient's leg, its end stops, winding temperatures
// and patient torques (sim/world/plant_world.h), and
//  - incremental motor encoders: a drive's counter reads world.encoder_start_counts[j] at
//    power-up (start()), wherever the joint is, then follows the motion, so the count alone
//    says nothing about the pose;
//  - the start pose of the world (fixed, or drawn with its seed around the neutral pose);
//  - a joint-side absolute sensor per joint, sampled every period_s, staggered by 1 ms per
//    joint (as its frames are on the bus), with its own offset error, noise and fault hooks.
// Without a world: absolute encoders at the initial pose and no joint sensors (ok = false).
#include <array>
#include <cstdint>
#include <memory>
#include <optional>

#include "hal/plant/plant_sensors.h"
#include "hal/robot_hardware.h"
#include "sim/params/robot_params.h"
#include "sim/plant/plant.h"
#include "sim/world/world.h"

namespace llrr::hal {

struct PlantHardwareConfig {
  sim::RobotParams robot{};
  sim::PlantOptions options{};
  double supply_V = 24.0;
  // gear_ratio of each is overwritten from robot.drives[j].gear_ratio by the constructor.
  std::array<plant::EncoderModel, kJointCount> encoders{};
  double current_resolution_A = 0.01;
  double current_noise_A = 0.0;  // standard deviation of additive Gaussian sensor noise
  std::uint64_t noise_seed = 1;
  TimeNs enable_delay_ns = 5'000'000;
  double drive_trip_current_A = 18.0;  // the drive's own protection; <= 0 disables it
  // The drives' command watchdog (PROTOCOL.md: 5 ms): armed from the first write, on every drive
  // whose enable is requested; 0 disables it.
  TimeNs command_timeout_ns = 0;
  // What a disabled (or faulted, or e-stopped) bridge does. Dynamic braking shorts the
  // windings (U = 0): the back-EMF brakes the joint, Kg^2 Km Ke / R ~ 6.9 N m s here, so a
  // limb released by a fault sinks slowly instead of falling. Floating opens every switch:
  // no braking at all. Real drives must be configured for the same behaviour as the board.
  bool brake_when_disabled = true;
  // The posture's neutral pose (or the board's initial_q_deg): the start pose without a world
  // or when the world does not give one, and the centre of a world's random start range.
  sim::Vec3 initial_q_rad = sim::Vec3::Zero();
  // Overrides every other start pose (llrr-firmware --start-q-deg).
  std::optional<sim::Vec3> start_q_rad;
  // The world to simulate; null: today's plant from `robot` (see the class comment).
  std::shared_ptr<const sim::World> world;
};

// The start pose the backend puts the plant at: start_q_rad, else the world's (fixed, or
// uniform within +-range_rad of initial_q_rad, drawn with the world's seed), else initial_q_rad.
sim::Vec3 start_pose_rad(const PlantHardwareConfig& config);

class PlantHardware final : public RobotHardware {
 public:
  // Throws std::invalid_argument for a world's joint sensor of more than 16 or fewer than
  // 1 bit, or a sampling period that is not positive.
  explicit PlantHardware(const PlantHardwareConfig& config);

  // Non-real-time: puts the plant at rest at start_pose_rad(), drives disabled, hooks
  // cleared, encoder counters at their power-up values, truth records restarted.
  // The plant's time origin is the `now` of the first read() after start(). Never fails.
  bool start() override;
  // Non-real-time: disables every drive. Idempotent.
  void stop() override;
  // Real-time, non-blocking (it computes, it never waits): integrates the plant to `now`
  // (ns, the caller's clock), then samples all three drives at `now`. Every joint is fresh
  // unless its feedback is being dropped by a hook. Always kOk.
  IoStatus read(TimeNs now, Feedback& out) noexcept override;
  // Real-time, non-blocking: latches duty (clamped to [-1, 1], non-finite -> 0) and enable
  // for each drive. `deadline` is ignored: delivery is instantaneous. Always kOk.
  IoStatus write(TimeNs now, TimeNs deadline, const Command& cmd) noexcept override;
  const char* name() const noexcept override { return "plant"; }
  const char* error() const noexcept override { return ""; }

  // --- hooks (fault injection and the patient); joint index 0..2, out-of-range ignored ---
  // Adds `counts` to a joint's reported encoder count from now on (a slipped/glitched encoder).
  void inject_encoder_offset(std::size_t joint, std::int32_t counts) noexcept;
  // Holds the reported count at its current value (true) or releases it (false).
  void freeze_encoder(std::size_t joint, bool frozen) noexcept;
  // The drive reports these fault bits (sticky) and opens its bridge, as a real fault would.
  void set_drive_fault(std::size_t joint, std::uint16_t bits) noexcept;
  // The current sensor reads `current_A` regardless of the real current; NaN releases it.
  void force_current_reading(std::size_t joint, double current_A) noexcept;
  // The drive's feedback stops arriving (fresh = false, old sample time) while true.
  void drop_feedback(std::size_t joint, bool dropped) noexcept;
  void set_estop(bool pressed) noexcept;
  // External joint torque (the patient's own effort), N m, + in the +q direction.
  void set_external_torque(std::size_t joint, double torque_Nm) noexcept;
  // Joint-side sensor faults (world only; no effect without one). Stuck: every later sample
  // repeats the last raw value, still fresh and ok. Jump: the sensor's angle is offset by
  // `offset_rad` more from now on (adds up). Burst: Gaussian noise of `std_rad` more, for
  // `duration_s` of plant time from now (a new burst replaces a running one).
  void joint_sensor_stuck(std::size_t joint) noexcept;
  void joint_sensor_jump(std::size_t joint, double offset_rad) noexcept;
  void joint_sensor_noise_burst(std::size_t joint, double std_rad, double duration_s) noexcept;

  // Ground truth, for tests, tools and the session's record after the loop (the controller,
  // estimator and supervisor never see it). Not real-time.
  const sim::Plant& plant() const noexcept { return *plant_; }
  const sim::World* world() const noexcept { return config_.world.get(); }
  // Smallest / largest true angle of each joint since start(), over every plant step.
  const sim::Vec3& min_q_rad() const noexcept { return min_q_rad_; }
  const sim::Vec3& max_q_rad() const noexcept { return max_q_rad_; }
  // Plant time (s since start()) of the last step in which any joint moved at
  // |qd| >= kStandstillSpeed_rad_s; 0 if none ever did. A joint is at standstill for the
  // fault matrix when this lies kStandstillHold_s before the end.
  static constexpr double kStandstillSpeed_rad_s = 0.01;
  static constexpr double kStandstillHold_s = 0.5;
  double last_motion_s() const noexcept { return last_motion_s_; }
  double time_s() const noexcept { return plant_->time_s(); }
  // Largest true movement of each joint since its bridge last went off (rad; reset whenever
  // the bridge is on again), and whether the bridge was ever on: what a limb did after the
  // drives let go of it.
  const sim::Vec3& moved_since_bridge_off_rad() const noexcept { return moved_off_rad_; }
  bool bridge_ever_on(std::size_t joint) const noexcept { return ever_on_[joint]; }
  // Largest contact torque of each end stop since start(), N m; 0 = never touched (or none).
  const sim::Vec3& end_stop_peak_torque_Nm() const noexcept { return plant_->end_stop_peak_torque_Nm(); }
  // Winding temperature of each motor now and its peak since start(), degC: the world's
  // thermal model; without one (has_thermal_model() false) they hold their initial value.
  const sim::Vec3& winding_temperature_C() const noexcept { return plant_->winding_temperature_C(); }
  const sim::Vec3& peak_winding_temperature_C() const noexcept { return plant_->peak_winding_temperature_C(); }
  bool has_thermal_model() const noexcept { return plant_->environment().has_thermal; }
  const PlantHardwareConfig& config() const noexcept { return config_; }
  // Terminal voltage applied during the last plant step (open bridge: the back-EMF).
  double applied_voltage_V(std::size_t joint) const noexcept { return applied_V_[joint]; }
  bool bridge_on(std::size_t joint) const noexcept { return drives_[joint].enabled; }

 private:
  struct JointSensorState {
    TimeNs next_sample_ns = 0;  // from the time origin
    TimeNs period_ns = 0;
    std::uint16_t raw = 0;
    bool ok = false;  // no sample yet
    TimeNs time_ns = 0;
    // hooks
    bool stuck = false;
    double jump_rad = 0.0;
    double burst_std_rad = 0.0;
    double burst_until_s = 0.0;  // plant time
  };
  struct DriveState {
    bool request = false;        // enable requested in the last write
    bool enabled = false;        // bridge on
    TimeNs request_since_ns = 0; // when the current enable request began
    std::uint16_t faults = 0;
    float duty = 0.0f;
    // hooks
    std::int32_t encoder_offset = 0;
    bool frozen = false;
    std::int32_t frozen_counts = 0;
    double forced_current_A = 0.0;
    bool current_forced = false;
    bool dropped = false;
    JointFeedback last{};
  };

  void integrate_to(double t_s) noexcept;
  void record_truth() noexcept;  // after every plant step
  // The watchdog: when no write came for command_timeout_ns before `now`, integrates to the
  // timeout's instant and latches kCommandTimeout on every drive with enable requested.
  void check_command_timeout(TimeNs now) noexcept;
  void update_drive_states(TimeNs now) noexcept;
  // Samples joint j's sensor when its next sample is due at `now`; fills the joint-sensor
  // fields of `f` (fresh only in the read that sampled).
  void sample_joint_sensor(std::size_t j, TimeNs now, JointFeedback& f) noexcept;

  PlantHardwareConfig config_;
  std::unique_ptr<sim::Plant> plant_;  // built once in the constructor; never reallocated
  std::array<DriveState, kJointCount> drives_{};
  std::array<plant::EncoderModel, kJointCount> encoders_{};  // as counting since start()
  std::array<JointSensorState, kJointCount> joint_sensors_{};
  plant::NoiseSource joint_sensor_noise_;
  sim::Vec3 min_q_rad_ = sim::Vec3::Zero();
  sim::Vec3 max_q_rad_ = sim::Vec3::Zero();
  double last_motion_s_ = 0.0;
  sim::Vec3 off_ref_q_rad_ = sim::Vec3::Zero();
  sim::Vec3 moved_off_rad_ = sim::Vec3::Zero();
  std::array<bool, kJointCount> ever_on_{};
  std::array<double, kJointCount> applied_V_{};
  sim::Vec3 tau_ext_Nm_ = sim::Vec3::Zero();
  plant::NoiseSource noise_;
  bool estop_ = false;
  bool has_epoch_ = false;
  TimeNs epoch_ns_ = 0;
  bool commanded_ = false;    // a write came since start()
  TimeNs last_write_ns_ = 0;
};

}  // namespace llrr::hal
