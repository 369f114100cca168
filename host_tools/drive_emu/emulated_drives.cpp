#include "host_tools/drive_emu/emulated_drives.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "hal/angle_counts.h"
#include "hal/can_protocol/emcy_codes.h"
#include "hal/can_protocol/sequence.h"

#include <linux/can/error.h>

namespace llrr::tools {
namespace {

constexpr double kDefaultGlitchRad = 10.0 * std::numbers::pi / 180.0;

std::uint16_t lowest_bit(std::uint16_t bits) noexcept {
  return static_cast<std::uint16_t>(bits & (~bits + 1u));
}

}  // namespace

EmulatedDrives::EmulatedDrives(const EmulatorConfig& config)
    : config_(config),
      protocol_(config.can),
      plant_(std::make_unique<hal::PlantHardware>(config.plant)),
      period_ns_(static_cast<hal::TimeNs>(std::llround(1e9 / config.rate_hz))),
      silence_done_(config.faults.silence.size(), false),
      fault_done_(config.faults.drive_faults.size(), false),
      glitch_done_(config.faults.encoder_glitches.size(), false),
      heartbeat_stop_done_(config.faults.heartbeat_stops.size(), false),
      bus_off_done_(config.faults.bus_offs.size(), false),
      rng_(config.faults.seed) {
  plant_->start();
  // A drive silenced from time 0 is one that never came up: not even its boot-up message.
  for (std::size_t i = 0; i < config_.faults.silence.size(); ++i) {
    if (config_.faults.silence[i].t_s > 0.0) continue;
    silence_done_[i] = true;
    drives_[static_cast<std::size_t>(config_.faults.silence[i].joint)].silent = true;
    injections_.push_back({config_.faults.silence[i].spec, config_.faults.silence[i].joint, 0, 0.0});
  }
  // A drive powered up with a latched hardware fault (--boot-fault): it keeps it through
  // every NMT reset, as a real drive keeps an application fault.
  for (const BootFault& b : config_.faults.boot_faults) {
    const auto j = static_cast<std::size_t>(b.joint);
    boot_faults_[j] = static_cast<std::uint16_t>(boot_faults_[j] | b.bits);
    plant_->set_drive_fault(j, b.bits);
    injections_.push_back({b.spec, b.joint, 0, 0.0});
  }
  // Fixes the plant's time origin at 0 and gives the first sample (drives disabled).
  plant_->read(0, last_fb_);
}

double EmulatedDrives::emulated_time_s() const noexcept {
  return static_cast<double>(stats_.cycles) / config_.rate_hz;
}

bool EmulatedDrives::transmitting(std::size_t j) const noexcept {
  return !stopped_answering_ && !drives_[j].silent;
}

bool EmulatedDrives::drop_this() noexcept {
  // Seeded: the same seed gives the same drops, whatever the timing.
  const double u = rng_.uniform01();
  return u * 100.0 < config_.faults.drop_feedback_pct;
}

void EmulatedDrives::heartbeat(std::size_t j, hal::TimeNs now_ns, std::vector<hal::CanFrame>& out, bool periodic) {
  const auto period_ns = static_cast<hal::TimeNs>(config_.can.heartbeat_period_ms) * 1'000'000;
  // Periodic ones keep their phase (due + period), so a late wake-up delays one heartbeat
  // and not every later one; after a state change, or when more than a period behind, the
  // period starts again from now.
  hal::TimeNs& next = drives_[j].next_heartbeat_ns;
  next = periodic ? next + period_ns : now_ns + period_ns;
  if (next <= now_ns) next = now_ns + period_ns;
  if (!transmitting(j) || drives_[j].heartbeat_stopped) return;
  hal::CanFrame f;
  if (protocol_.encode_heartbeat({static_cast<hal::Joint>(j), drives_[j].nmt}, f) == hal::EncodeResult::kOk) {
    out.push_back(f);
    ++stats_.heartbeats;
  }
}

void EmulatedDrives::set_state(std::size_t j, hal::NmtState s, hal::TimeNs now_ns, std::vector<hal::CanFrame>& out) {
  const bool changed = drives_[j].nmt != s;
  drives_[j].nmt = s;
  if (s != hal::NmtState::kOperational) {
    // Leaving OPERATIONAL opens the bridge: the drive follows commands only there.
    drives_[j].enable_requested = false;
    last_cmd_.joints[j] = hal::JointCommand{};
    plant_->write(plant_t_ns_, plant_t_ns_ + period_ns_, last_cmd_);
  }
  if (changed) heartbeat(j, now_ns, out);
}

void EmulatedDrives::boot(hal::TimeNs now_ns, std::vector<hal::CanFrame>& out) {
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    drives_[j].nmt = hal::NmtState::kBootUp;
    heartbeat(j, now_ns, out);  // the boot-up message
    set_state(j, hal::NmtState::kPreOperational, now_ns, out);
  }
}

void EmulatedDrives::on_nmt(const hal::NmtMessage& m, hal::TimeNs now_ns, std::vector<hal::CanFrame>& out) {
  ++stats_.nmt;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    if (m.node_id != 0 && m.node_id != config_.can.drives[j].node_id) continue;
    switch (m.command) {
      case hal::NmtCommand::kStart: set_state(j, hal::NmtState::kOperational, now_ns, out); break;
      case hal::NmtCommand::kStop: set_state(j, hal::NmtState::kStopped, now_ns, out); break;
      case hal::NmtCommand::kEnterPreOperational: set_state(j, hal::NmtState::kPreOperational, now_ns, out); break;
      case hal::NmtCommand::kResetNode:
      case hal::NmtCommand::kResetCommunication:
        // The emulator resets communication for both (a real reset node also restarts the
        // drive's application, counters from power-up included, which is not modelled).
        reset_communication(j, now_ns, out);
        break;
    }
  }
}

void EmulatedDrives::reset_communication(std::size_t j, hal::TimeNs now_ns, std::vector<hal::CanFrame>& out) {
  ++stats_.resets;
  // Initialisation: the bridge is released, as on leaving OPERATIONAL by any transition.
  drives_[j].nmt = hal::NmtState::kBootUp;
  drives_[j].enable_requested = false;
  last_cmd_.joints[j] = hal::JointCommand{};
  plant_->write(plant_t_ns_, plant_t_ns_ + period_ns_, last_cmd_);
  // The command watchdog is communication: its latched timeout goes with the reset. The
  // plant's one fault-clearing path is the drive's own (an enable raised after a release
  // clears the sticky bits): raised and released at the same plant instant, so nothing is
  // enabled, then every other fault bit (the application's: hardware) latched again.
  if ((last_fb_.joints[j].faults & hal::drive_fault::kCommandTimeout) != 0) {
    const auto keep = static_cast<std::uint16_t>(last_fb_.joints[j].faults & ~hal::drive_fault::kCommandTimeout);
    hal::Command c = last_cmd_;
    c.joints[j] = hal::JointCommand{0.0f, true};
    plant_->write(plant_t_ns_, plant_t_ns_ + period_ns_, c);
    plant_->write(plant_t_ns_, plant_t_ns_ + period_ns_, last_cmd_);
    if (keep != 0) plant_->set_drive_fault(j, keep);
    plant_->read(plant_t_ns_, last_fb_);
  }
  drives_[j].faults = last_fb_.joints[j].faults;
  // CiA 301: the boot-up message, then PRE-OPERATIONAL (announced by its heartbeat).
  heartbeat(j, now_ns, out);
  set_state(j, hal::NmtState::kPreOperational, now_ns, out);
}

void EmulatedDrives::error_frame(std::uint32_t classes, std::uint8_t ctrl, std::uint8_t tec, std::uint8_t rec,
                                 std::vector<hal::CanFrame>& out) {
  hal::CanFrame f;
  f.error = true;
  f.id = classes;
  f.len = 8;
  f.data[1] = ctrl;
  f.data[6] = tec;
  f.data[7] = rec;
  out.push_back(f);
  ++stats_.error_frames;
}

void EmulatedDrives::apply_injections(double t_s, std::vector<hal::CanFrame>& out) {
  const FaultPlan& p = config_.faults;
  constexpr double kEps = 1e-9;
  for (std::size_t i = 0; i < p.silence.size(); ++i) {
    if (silence_done_[i] || t_s + kEps < p.silence[i].t_s) continue;
    silence_done_[i] = true;
    drives_[static_cast<std::size_t>(p.silence[i].joint)].silent = true;
    injections_.push_back({p.silence[i].spec, p.silence[i].joint, stats_.cycles, t_s});
  }
  for (std::size_t i = 0; i < p.bus_offs.size(); ++i) {
    // A node that went bus-off takes no part in the bus any more: for everyone else it is
    // silent (only its own controller knows why).
    if (bus_off_done_[i] || t_s + kEps < p.bus_offs[i].t_s) continue;
    bus_off_done_[i] = true;
    drives_[static_cast<std::size_t>(p.bus_offs[i].joint)].silent = true;
    injections_.push_back({p.bus_offs[i].spec, p.bus_offs[i].joint, stats_.cycles, t_s});
  }
  if (p.no_ack_s && !no_ack_ && t_s + kEps >= *p.no_ack_s) {
    // The drives' logic loses power: no node sends anything, and no node acknowledges, so the
    // controller's own CAN interface reports each frame it sends as unacknowledged.
    no_ack_ = true;
    stopped_answering_ = true;
    injections_.push_back({"no-ack", -1, stats_.cycles, t_s});
  }
  if (p.error_passive_s && !error_passive_done_ && t_s + kEps >= *p.error_passive_s) {
    // A disturbed bus: the controller's interface reports error-passive N times (TEC 128+),
    // then recovers to error-active. Frames still get through: an advisory, not a fault.
    error_passive_done_ = true;
    for (int k = 0; k < p.error_passive_frames; ++k) {
      error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_TX_PASSIVE, 130, 0, out);
    }
    error_frame(CAN_ERR_CRTL | CAN_ERR_CNT, CAN_ERR_CRTL_ACTIVE, 90, 0, out);
    injections_.push_back({"error-passive", -1, stats_.cycles, t_s});
  }
  for (std::size_t i = 0; i < p.heartbeat_stops.size(); ++i) {
    if (heartbeat_stop_done_[i] || t_s + kEps < p.heartbeat_stops[i].t_s) continue;
    heartbeat_stop_done_[i] = true;
    drives_[static_cast<std::size_t>(p.heartbeat_stops[i].joint)].heartbeat_stopped = true;
    injections_.push_back({p.heartbeat_stops[i].spec, p.heartbeat_stops[i].joint, stats_.cycles, t_s});
  }
  for (std::size_t i = 0; i < p.drive_faults.size(); ++i) {
    if (fault_done_[i] || t_s + kEps < p.drive_faults[i].t_s) continue;
    fault_done_[i] = true;
    plant_->set_drive_fault(static_cast<std::size_t>(p.drive_faults[i].joint), hal::drive_fault::kInternal);
    injections_.push_back({p.drive_faults[i].spec, p.drive_faults[i].joint, stats_.cycles, t_s});
  }
  for (std::size_t i = 0; i < p.encoder_glitches.size(); ++i) {
    if (glitch_done_[i] || t_s + kEps < p.encoder_glitches[i].t_s) continue;
    glitch_done_[i] = true;
    const auto j = static_cast<std::size_t>(p.encoder_glitches[i].joint);
    std::int32_t counts = p.encoder_glitches[i].counts;
    if (counts == 0) {
      const auto& e = config_.plant.encoders[j];
      const double per_rad = hal::encoder_counts_per_joint_rad(static_cast<double>(e.counts_per_motor_rev),
                                                               config_.plant.robot.drives[j].gear_ratio);
      counts = static_cast<std::int32_t>(std::lround(kDefaultGlitchRad * per_rad));
    }
    plant_->inject_encoder_offset(j, counts);
    injections_.push_back({p.encoder_glitches[i].spec, p.encoder_glitches[i].joint, stats_.cycles, t_s});
  }
  if (p.estop_s && !estop_done_ && t_s + kEps >= *p.estop_s) {
    estop_done_ = true;
    plant_->set_estop(true);
    injections_.push_back({"estop", -1, stats_.cycles, t_s});
  }
  if (p.stop_answering_s && !stopped_answering_ && t_s + kEps >= *p.stop_answering_s) {
    stopped_answering_ = true;
    injections_.push_back({"stop-answering", -1, stats_.cycles, t_s});
  }
}

void EmulatedDrives::refresh_faults(std::vector<hal::CanFrame>& out) {
  const double t_s = emulated_time_s();
  const double inhibit_s = 1e-3 * config_.can.emcy_inhibit_ms;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    Drive& d = drives_[j];
    d.faults = last_fb_.joints[j].faults;
    if (d.faults == d.emcy_faults || t_s - d.last_emcy_t_s < inhibit_s - 1e-12) continue;
    hal::EmcyMessage m;
    m.joint = static_cast<hal::Joint>(j);
    m.faults = d.faults;
    m.error_register = hal::error_register_for(d.faults);
    const auto fresh_bits = static_cast<std::uint16_t>(d.faults & ~d.emcy_faults);
    m.error_code = d.faults == 0 ? hal::emcy_code::kErrorReset
                                 : hal::emcy_code_for(lowest_bit(fresh_bits != 0 ? fresh_bits : d.faults));
    d.emcy_faults = d.faults;
    d.last_emcy_t_s = t_s;
    hal::CanFrame f;
    if (transmitting(j) && protocol_.encode_emcy(m, f) == hal::EncodeResult::kOk) {
      out.push_back(f);
      ++stats_.emcys;
    }
  }
}

void EmulatedDrives::send(const hal::CanFrame& f, hal::TimeNs now_ns, std::vector<hal::CanFrame>& out) {
  if (config_.faults.delay_feedback_ms > 0.0) {
    delayed_.push_back({now_ns + static_cast<hal::TimeNs>(std::llround(config_.faults.delay_feedback_ms * 1e6)), f});
  } else {
    out.push_back(f);
  }
}

void EmulatedDrives::on_command(const hal::CommandMessage& m, hal::TimeNs now_ns, std::vector<hal::CanFrame>& out) {
  ++stats_.commands;
  last_command_ns_ = now_ns;
  bool any_operational = false;
  hal::Command cmd = m.command;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    if (drives_[j].nmt == hal::NmtState::kOperational) {
      any_operational = true;
    } else {
      cmd.joints[j] = hal::JointCommand{};
    }
    drives_[j].enable_requested = cmd.joints[j].enable;
  }
  if (!any_operational) return;  // PDOs are only processed in OPERATIONAL

  // This command opens cycle N (= cycles + 1), the period [N - 1, N) of emulated time; what
  // is due by its start acts on this very answer and is recorded as cycle N.
  ++stats_.cycles;
  apply_injections(static_cast<double>(stats_.cycles - 1) / config_.rate_hz, out);
  if (no_ack_) error_frame(CAN_ERR_ACK, 0, 0, 0, out);
  CommandRecord rec;
  rec.cycle = stats_.cycles;
  rec.sequence = m.sequence;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    if (cmd.joints[j].enable) rec.enable_mask = static_cast<std::uint8_t>(rec.enable_mask | (1u << j));
    rec.max_abs_duty = std::max(rec.max_abs_duty, std::fabs(cmd.joints[j].duty));
  }

  // Lockstep: this command drives the plant for exactly one period, then the drives sample.
  last_cmd_ = cmd;
  plant_->write(plant_t_ns_, plant_t_ns_ + period_ns_, cmd);
  // A boot fault's condition persists (broken hardware): no enable edge clears it.
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    if (boot_faults_[j] != 0) plant_->set_drive_fault(j, boot_faults_[j]);
  }
  plant_t_ns_ += period_ns_;
  plant_->read(plant_t_ns_, last_fb_);
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    rec.duty[j] = cmd.joints[j].duty;
    rec.q_true_rad[j] = plant_->plant().state().q_rad[static_cast<Eigen::Index>(j)];
  }
  refresh_faults(out);

  const bool dropping = config_.faults.drop_feedback_pct > 0.0 &&
                        emulated_time_s() - 1.0 / config_.rate_hz + 1e-9 >= config_.faults.drop_from_s;
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    if (drives_[j].nmt != hal::NmtState::kOperational) continue;
    if (!transmitting(j)) {
      ++stats_.feedback_silenced;
      continue;
    }
    const hal::JointFeedback& s = last_fb_.joints[j];
    hal::FeedbackMessage fm;
    fm.joint = static_cast<hal::Joint>(j);
    fm.encoder_counts = s.encoder_counts;
    // The wire carries +-32.767 A; a drive saturates its report rather than go silent.
    fm.current_A = std::clamp(s.current_A, -32.767f, 32.767f);
    fm.status = s.status;
    // The e-stop opens every drive's STO input: the drive reports it whatever the plant's
    // hook models of the power it cuts.
    if (estop_done_) fm.status = static_cast<std::uint16_t>(fm.status | hal::status::kSafeTorqueOff);
    fm.faults = s.faults;
    fm.sequence = m.sequence;
    hal::CanFrame f;
    if (protocol_.encode_feedback(fm, f) == hal::EncodeResult::kOk) {
      if (dropping && drop_this()) {
        ++stats_.feedback_dropped;
        rec.dropped_mask = static_cast<std::uint8_t>(rec.dropped_mask | (1u << j));
      } else {
        rec.sent_mask = static_cast<std::uint8_t>(rec.sent_mask | (1u << j));
        send(f, now_ns, out);
        ++stats_.feedback_sent;
      }
    }
    // Right after the answer, on the schedule; --drop-feedback loses feedback frames only.
    if (!hal::joint_sensor_due(m.sequence, config_.can.joint_sensor_period_cycles, j)) continue;
    hal::JointSensorMessage js;
    js.joint = fm.joint;
    js.raw = s.joint_sensor_raw;
    js.ok = s.joint_sensor_ok;
    js.sequence = m.sequence;
    if (protocol_.encode_joint_sensor(js, f) != hal::EncodeResult::kOk) {
      ++stats_.joint_sensor_unencodable;
      continue;
    }
    send(f, now_ns, out);
    ++stats_.joint_sensor_sent;
  }
  commands_.push_back(rec);
}

void EmulatedDrives::on_frame(const hal::CanFrame& f, hal::TimeNs now_ns, std::vector<hal::CanFrame>& out) {
  ++stats_.frames_in;
  hal::DecodedFrame d;
  if (protocol_.decode(f, d) != hal::DecodeResult::kOk) {
    ++stats_.malformed_in;
    return;
  }
  switch (d.type.kind) {
    case hal::FrameKind::kCommand: on_command(d.command, now_ns, out); break;
    case hal::FrameKind::kNmt: on_nmt(d.nmt, now_ns, out); break;
    case hal::FrameKind::kSdoRequest: on_sdo(d.sdo, out); break;
    default: break;  // SYNC, other drives' frames: nothing for a drive to do
  }
}

hal::sdo::ServerObjects EmulatedDrives::sdo_objects(std::size_t j) const noexcept {
  hal::sdo::ServerObjects o;
  o.device_type = kDeviceType;
  o.error_register = hal::error_register_for(drives_[j].faults);
  o.heartbeat_producer_ms = static_cast<std::uint16_t>(config_.can.heartbeat_period_ms);
  o.vendor_id = kVendorId;
  o.product_code = kProductCode;
  o.revision = kRevision;
  o.serial = kSerialBase + config_.can.drives[j].node_id;
  return o;
}

void EmulatedDrives::on_sdo(const hal::SdoMessage& m, std::vector<hal::CanFrame>& out) {
  const auto j = static_cast<std::size_t>(m.joint);
  // CiA 301: SDO is served in PRE-OPERATIONAL and OPERATIONAL, not in STOPPED.
  if (j >= hal::kJointCount || !transmitting(j) || drives_[j].nmt == hal::NmtState::kStopped) return;
  ++stats_.sdo_requests;
  hal::CanFrame f;
  if (protocol_.encode_sdo_response(hal::sdo::serve(m, sdo_objects(j)), f) == hal::EncodeResult::kOk) out.push_back(f);
}

void EmulatedDrives::tick(hal::TimeNs now_ns, std::vector<hal::CanFrame>& out) {
  while (!delayed_.empty() && delayed_.front().due_ns <= now_ns) {
    if (!stopped_answering_) out.push_back(delayed_.front().frame);
    delayed_.pop_front();
  }
  for (std::size_t j = 0; j < hal::kJointCount; ++j) {
    if (now_ns >= drives_[j].next_heartbeat_ns) heartbeat(j, now_ns, out, true);
  }
  if (config_.command_timeout_ns > 0 && stats_.commands > 0 &&
      now_ns - last_command_ns_ > config_.command_timeout_ns) {
    bool tripped = false;
    for (std::size_t j = 0; j < hal::kJointCount; ++j) {
      Drive& d = drives_[j];
      if (d.nmt != hal::NmtState::kOperational || !d.enable_requested ||
          (d.faults & hal::drive_fault::kCommandTimeout) != 0) {
        continue;
      }
      plant_->set_drive_fault(j, hal::drive_fault::kCommandTimeout);
      // Between commands: the next answer (cycle cycles + 1) is the first to show it.
      injections_.push_back({std::string("command-timeout:") + hal::kJointNames[j], static_cast<int>(j),
                             stats_.cycles + 1, emulated_time_s()});
      tripped = true;
    }
    if (tripped) {
      // Sample at the same plant time (no integration) so the faults show, and announce them.
      plant_->read(plant_t_ns_, last_fb_);
      refresh_faults(out);
    }
  }
}

hal::TimeNs EmulatedDrives::next_due_ns() const noexcept {
  hal::TimeNs t = drives_[0].next_heartbeat_ns;
  for (const Drive& d : drives_) t = std::min(t, d.next_heartbeat_ns);
  if (!delayed_.empty()) t = std::min(t, delayed_.front().due_ns);
  if (config_.command_timeout_ns > 0 && stats_.commands > 0) {
    bool armed = false;
    for (const Drive& d : drives_) armed = armed || (d.enable_requested && (d.faults & hal::drive_fault::kCommandTimeout) == 0);
    if (armed) t = std::min(t, last_command_ns_ + config_.command_timeout_ns + 1);
  }
  return t;
}

}  // namespace llrr::tools
