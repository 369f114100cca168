#include "host_tools/candecode/frame_signals.h"

#include <linux/can/error.h>

#include "hal/types.h"

namespace llrr::tools {
namespace {

using hal::drive_fault::kCommandTimeout;
using hal::drive_fault::kEncoder;
using hal::drive_fault::kInternal;
using hal::drive_fault::kOvercurrent;
using hal::drive_fault::kOvertemperature;
using hal::drive_fault::kOvervoltage;
using hal::drive_fault::kUndervoltage;

double bit(std::uint32_t word, std::uint32_t mask) noexcept { return (word & mask) != 0 ? 1.0 : 0.0; }

void add_faults(SignalList& s, std::uint16_t faults) noexcept {
  s.add("fault_overcurrent", bit(faults, kOvercurrent));
  s.add("fault_overtemperature", bit(faults, kOvertemperature));
  s.add("fault_undervoltage", bit(faults, kUndervoltage));
  s.add("fault_overvoltage", bit(faults, kOvervoltage));
  s.add("fault_encoder", bit(faults, kEncoder));
  s.add("fault_command_timeout", bit(faults, kCommandTimeout));
  s.add("fault_internal", bit(faults, kInternal));
}

}  // namespace

SignalList signals_of(const hal::DecodedFrame& f) noexcept {
  SignalList s;
  switch (f.type.kind) {
    case hal::FrameKind::kNmt:
      s.add("command", static_cast<double>(f.nmt.command));
      s.add("node_id", f.nmt.node_id);
      break;
    case hal::FrameKind::kSync: break;
    case hal::FrameKind::kCommand: {
      const hal::Command& c = f.command.command;
      s.add("duty_hip", c.joints[0].duty, "", false);
      s.add("duty_knee", c.joints[1].duty, "", false);
      s.add("duty_ankle", c.joints[2].duty, "", false);
      s.add("enable_hip", c.joints[0].enable ? 1 : 0);
      s.add("enable_knee", c.joints[1].enable ? 1 : 0);
      s.add("enable_ankle", c.joints[2].enable ? 1 : 0);
      s.add("sequence", f.command.sequence);
      break;
    }
    case hal::FrameKind::kFeedback: {
      const hal::FeedbackMessage& m = f.feedback;
      s.add("encoder_counts", m.encoder_counts, "counts");
      s.add("current", m.current_A, "A", false);
      s.add("status_ready", bit(m.status, hal::status::kReady));
      s.add("status_enabled", bit(m.status, hal::status::kEnabled));
      s.add("status_fault", bit(m.status, hal::status::kFault));
      s.add("status_sto", bit(m.status, hal::status::kSafeTorqueOff));
      s.add("status_motor_power", bit(m.status, hal::status::kMotorPower));
      add_faults(s, m.faults);
      s.add("sequence", m.sequence);
      break;
    }
    case hal::FrameKind::kEmcy:
      s.add("error_code", f.emcy.error_code);
      s.add("error_register", f.emcy.error_register);
      s.add("joint", static_cast<double>(f.emcy.joint));
      add_faults(s, f.emcy.faults);
      break;
    case hal::FrameKind::kHeartbeat: s.add("nmt_state", static_cast<double>(f.heartbeat.state)); break;
    case hal::FrameKind::kJointSensor:
      s.add("joint_angle_raw", f.joint_sensor.raw, "counts");
      s.add("joint_sensor_ok", f.joint_sensor.ok ? 1 : 0);
      s.add("sequence", f.joint_sensor.sequence);
      break;
    case hal::FrameKind::kSdoRequest:
    case hal::FrameKind::kSdoResponse:
      s.add("command", f.sdo.command);
      s.add("index", f.sdo.index);
      s.add("sub_index", f.sdo.sub_index);
      s.add("data", f.sdo.data);
      break;
  }
  return s;
}

SignalList error_frame_signals(std::uint32_t class_bits, const std::uint8_t* data, std::uint8_t len) noexcept {
  SignalList s;
  auto byte = [&](std::size_t i) -> std::uint8_t { return i < len ? data[i] : 0; };
  if (class_bits & CAN_ERR_TX_TIMEOUT) s.add("tx_timeout", 1);
  if (class_bits & CAN_ERR_LOSTARB) s.add("lost_arbitration_bit", byte(0));
  if (class_bits & CAN_ERR_CRTL) {
    const std::uint8_t d = byte(1);
    s.add("controller", 1);
    if (d & CAN_ERR_CRTL_RX_OVERFLOW) s.add("controller_rx_overflow", 1);
    if (d & CAN_ERR_CRTL_TX_OVERFLOW) s.add("controller_tx_overflow", 1);
    if (d & CAN_ERR_CRTL_RX_WARNING) s.add("controller_rx_warning", 1);
    if (d & CAN_ERR_CRTL_TX_WARNING) s.add("controller_tx_warning", 1);
    if (d & CAN_ERR_CRTL_RX_PASSIVE) s.add("controller_rx_passive", 1);
    if (d & CAN_ERR_CRTL_TX_PASSIVE) s.add("controller_tx_passive", 1);
    if (d & CAN_ERR_CRTL_ACTIVE) s.add("controller_active", 1);
  }
  if (class_bits & CAN_ERR_PROT) {
    s.add("protocol_type", byte(2));
    s.add("protocol_location", byte(3));
  }
  if (class_bits & CAN_ERR_TRX) s.add("transceiver", byte(4));
  if (class_bits & CAN_ERR_ACK) s.add("no_ack", 1);
  if (class_bits & CAN_ERR_BUSOFF) s.add("bus_off", 1);
  if (class_bits & CAN_ERR_BUSERROR) s.add("bus_error", 1);
  if (class_bits & CAN_ERR_RESTARTED) s.add("restarted", 1);
  if (class_bits & CAN_ERR_CNT) {
    s.add("tx_error_count", byte(6));
    s.add("rx_error_count", byte(7));
  }
  return s;
}

}  // namespace llrr::tools
