#pragma once
// The three LLRR drives as the bus sees them, with the plant behind them: what llrr-drive-emu
// runs, kept apart from any socket so tests can drive it frame by frame or run it on vcan.
//
// Each drive: CiA 301 NMT (boot-up -> PRE-OPERATIONAL -> NMT start -> OPERATIONAL; stop,
// pre-operational, resets), a heartbeat every heartbeat_period_ms (and at once on a state
// change), EMCY on every change of its latched faults (inhibit time in emulated time), and a
// command timeout: an enabled drive that hears no valid command for command_timeout_ms (wall
// clock) opens its bridge and latches kCommandTimeout.
// The plant (hal::PlantHardware: the same simulated H-bridges, encoders, current sensors and
// joint sensors as the in-process backend) advances by exactly one control period per command
// answered: lockstep with the bus, so timing noise never changes the physics. Each answer
// carries the command's sequence and samples the plant at the end of that period; its status
// bits (the STO and motor-power bits included) are the plant's. The drive whose turn the
// command's sequence makes it (joint_sensor_due()) follows its answer with its joint-sensor
// frame, the plant's latest joint_sensor_raw/ok.
// The e-stop of the fault plan presses the plant's e-stop hook, as the in-process --inject
// estop@T does, and opens every drive's STO input: from then on each feedback has
// kSafeTorqueOff.
// Times passed in are wall-clock ns (CLOCK_MONOTONIC); nothing here reads a clock.
#include <array>
#include <cstdint>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include "hal/can_protocol/drive_protocol.h"
#include "hal/can_protocol/sdo.h"
#include "hal/plant/plant_hardware.h"
#include "hal/plant/plant_sensors.h"
#include "host_tools/drive_emu/fault_plan.h"

namespace llrr::tools {

struct EmulatorConfig {
  hal::CanConfig can{};
  hal::PlantHardwareConfig plant{};
  double rate_hz = 1000.0;
  hal::TimeNs command_timeout_ns = 5'000'000;  // 0: no command timeout
  FaultPlan faults{};
};

// One answered command, as the emulator saw it (the tests' view of what the controller did).
struct CommandRecord {
  std::uint64_t cycle = 0;  // 1 = the first command answered
  std::uint8_t sequence = 0;
  std::uint8_t enable_mask = 0;  // bit j: joint j enable requested
  float max_abs_duty = 0.0f;
  std::uint8_t dropped_mask = 0;  // bit j: joint j's answer dropped by --drop-feedback
  std::uint8_t sent_mask = 0;     // bit j: joint j's answer sent (or queued when delayed)
  // The command's duty per joint as received (wire-quantised; 0 for a drive not OPERATIONAL).
  std::array<float, hal::kJointCount> duty{};
  // The plant's TRUE joint angles at the end of this period, where the answers sampled it:
  // the ground truth a bench test compares the firmware's estimate and reference with.
  std::array<double, hal::kJointCount> q_true_rad{};
};

struct InjectionRecord {
  std::string what;  // the spec, or "command-timeout:JOINT"
  int joint = -1;
  std::uint64_t cycle = 0;  // applied before answering this command cycle
  double t_s = 0.0;         // emulated time (cycle - 1) / rate
};

struct EmulatorStats {
  std::uint64_t frames_in = 0;
  std::uint64_t commands = 0;          // valid commands seen in any state
  std::uint64_t cycles = 0;            // commands answered (plant periods advanced)
  std::uint64_t malformed_in = 0;
  std::uint64_t feedback_sent = 0;
  std::uint64_t feedback_dropped = 0;  // by --drop-feedback
  std::uint64_t feedback_silenced = 0; // by --silence / --stop-answering
  std::uint64_t joint_sensor_sent = 0;
  std::uint64_t joint_sensor_unencodable = 0;  // a reading beyond the wire's 14 bits: not sent
  std::uint64_t heartbeats = 0;
  std::uint64_t emcys = 0;
  std::uint64_t nmt = 0;
  std::uint64_t resets = 0;  // NMT reset communication / reset node, per drive
  std::uint64_t sdo_requests = 0;  // SDO requests answered (values and aborts)
  std::uint64_t error_frames = 0;  // error frames reported in the controller's name (--no-ack, --error-passive)
};

class EmulatedDrives {
 public:
  // What the emulated drives' SDO server reports (1000h, 1018h): placeholders of the emulator,
  // not a CiA-registered vendor. Revision 1.0 (major in bits 16-31); serial kSerialBase + node.
  static constexpr std::uint32_t kDeviceType = 0x00000000;  // no standardised device profile
  static constexpr std::uint32_t kVendorId = 0x4C4C5252;    // "LLRR"
  static constexpr std::uint32_t kProductCode = 0x00000001;
  static constexpr std::uint32_t kRevision = 0x00010000;
  static constexpr std::uint32_t kSerialBase = 1000;

  explicit EmulatedDrives(const EmulatorConfig& config);

  // Power-on at wall time `now_ns`: every drive sends its boot-up message and enters
  // PRE-OPERATIONAL. Frames to send go to `out`.
  void boot(hal::TimeNs now_ns, std::vector<hal::CanFrame>& out);
  // One frame from the bus.
  void on_frame(const hal::CanFrame& f, hal::TimeNs now_ns, std::vector<hal::CanFrame>& out);
  // Time-driven duties: heartbeats, command timeouts, delayed feedback now due.
  void tick(hal::TimeNs now_ns, std::vector<hal::CanFrame>& out);
  // The earliest wall time at which tick() has something to do.
  hal::TimeNs next_due_ns() const noexcept;

  const EmulatorStats& stats() const noexcept { return stats_; }
  const hal::CanConfig& protocol_config() const noexcept { return config_.can; }
  double rate_hz() const noexcept { return config_.rate_hz; }
  const std::vector<CommandRecord>& commands() const noexcept { return commands_; }
  const std::vector<InjectionRecord>& injections() const noexcept { return injections_; }
  hal::NmtState nmt_state(std::size_t joint) const noexcept { return drives_[joint].nmt; }
  hal::TimeNs last_command_ns() const noexcept { return last_command_ns_; }
  bool any_command() const noexcept { return stats_.commands > 0; }
  double emulated_time_s() const noexcept;
  const hal::PlantHardware& plant() const noexcept { return *plant_; }
  // Faults the drive currently latches (as its next feedback will report them).
  std::uint16_t faults(std::size_t joint) const noexcept { return drives_[joint].faults; }

 private:
  struct Drive {
    hal::NmtState nmt = hal::NmtState::kBootUp;
    hal::TimeNs next_heartbeat_ns = 0;
    std::uint16_t faults = 0;         // as last sampled from the plant
    std::uint16_t emcy_faults = 0;    // as last announced by EMCY
    double last_emcy_t_s = -1e9;
    bool enable_requested = false;
    bool silent = false;
    bool heartbeat_stopped = false;  // --stop-heartbeat: its heartbeat producer failed
  };
  struct Delayed {
    hal::TimeNs due_ns;
    hal::CanFrame frame;
  };

  void on_command(const hal::CommandMessage& m, hal::TimeNs now_ns, std::vector<hal::CanFrame>& out);
  void on_nmt(const hal::NmtMessage& m, hal::TimeNs now_ns, std::vector<hal::CanFrame>& out);
  void on_sdo(const hal::SdoMessage& m, std::vector<hal::CanFrame>& out);
  hal::sdo::ServerObjects sdo_objects(std::size_t j) const noexcept;
  void reset_communication(std::size_t j, hal::TimeNs now_ns, std::vector<hal::CanFrame>& out);
  void set_state(std::size_t j, hal::NmtState s, hal::TimeNs now_ns, std::vector<hal::CanFrame>& out);
  void heartbeat(std::size_t j, hal::TimeNs now_ns, std::vector<hal::CanFrame>& out, bool periodic = false);
  void apply_injections(double t_s, std::vector<hal::CanFrame>& out);
  void error_frame(std::uint32_t classes, std::uint8_t ctrl, std::uint8_t tec, std::uint8_t rec,
                   std::vector<hal::CanFrame>& out);
  void refresh_faults(std::vector<hal::CanFrame>& out);
  bool transmitting(std::size_t j) const noexcept;
  bool drop_this() noexcept;
  void send(const hal::CanFrame& f, hal::TimeNs now_ns, std::vector<hal::CanFrame>& out);

  EmulatorConfig config_;
  hal::DriveProtocol protocol_;
  std::unique_ptr<hal::PlantHardware> plant_;
  hal::TimeNs period_ns_;
  hal::TimeNs plant_t_ns_ = 0;
  std::array<Drive, hal::kJointCount> drives_{};
  hal::Feedback last_fb_{};
  hal::Command last_cmd_{};
  hal::TimeNs last_command_ns_ = 0;
  std::array<std::uint16_t, hal::kJointCount> boot_faults_{};  // --boot-fault bits, per drive
  bool stopped_answering_ = false;
  bool estop_done_ = false;
  std::vector<bool> silence_done_, fault_done_, glitch_done_, heartbeat_stop_done_, bus_off_done_;
  bool no_ack_ = false;             // --no-ack in effect: every command is reported unacknowledged
  bool error_passive_done_ = false;
  hal::plant::NoiseSource rng_;  // SplitMix64: the same seed gives the same drops
  std::deque<Delayed> delayed_;
  EmulatorStats stats_{};
  std::vector<CommandRecord> commands_;
  std::vector<InjectionRecord> injections_;
};

}  // namespace llrr::tools
