#pragma once
// llrr-drive-emu's fault injection, parsed once from the command line. Times T are seconds
// of EMULATED time: commands answered / loop rate, counted from the first command after NMT
// start (so host or VM timing noise never moves a fault). Not real-time.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace llrr::tools {

struct TimedJointFault {
  std::string spec;    // as given
  int joint = 0;       // 0 hip, 1 knee, 2 ankle
  double t_s = 0.0;
  std::int32_t counts = 0;  // encoder glitch only; 0 = the default (10 deg of joint angle)
};

// --boot-fault JOINT[:FAULT]: the drive powers up with that hardware fault latched (FAULT one
// of overcurrent, overtemperature, undervoltage, overvoltage, encoder, internal; default
// internal). It survives NMT resets: the controller must refuse it at start-up.
struct BootFault {
  std::string spec;
  int joint = 0;
  std::uint16_t bits = 0;  // hal::drive_fault::*
};

struct FaultPlan {
  double drop_feedback_pct = 0.0;  // --drop-feedback PCT[@T]: each feedback frame dropped with PCT %
  double drop_from_s = 0.0;
  std::uint64_t seed = 1;          // --seed: the drop sequence is a pure function of it
  double delay_feedback_ms = 0.0;  // --delay-feedback-ms MS: every feedback frame sent MS later (wall)
  std::vector<TimedJointFault> silence;           // --silence JOINT[@T]
  std::vector<TimedJointFault> heartbeat_stops;   // --stop-heartbeat JOINT@T: heartbeats stop, answers go on
  std::vector<TimedJointFault> drive_faults;      // --drive-fault JOINT@T
  std::vector<TimedJointFault> encoder_glitches;  // --encoder-glitch JOINT@T[:COUNTS]
  std::optional<double> stop_answering_s;         // --stop-answering T (or --stop-answering@T)
  std::optional<double> estop_s;                  // --estop T (or --estop@T): the e-stop is pressed
  std::vector<BootFault> boot_faults;             // --boot-fault JOINT[:FAULT]
  std::vector<TimedJointFault> bus_offs;          // --bus-off JOINT@T: that drive's CAN controller goes bus-off
  std::optional<double> no_ack_s;                 // --no-ack T: the drives' logic loses power
  std::optional<double> error_passive_s;          // --error-passive T[:N]: a burst of N error-passive reports
  int error_passive_frames = 10;
};

// Each throws std::invalid_argument naming the spec and the accepted form.
TimedJointFault parse_joint_at(const std::string& spec, bool time_required, bool counts_allowed);
void parse_drop(const std::string& spec, FaultPlan& plan);
int parse_joint_name(const std::string& name);  // hip|knee|ankle or 0..2
BootFault parse_boot_fault(const std::string& spec);
// T[:N], N in [1, 1000] (default 10).
void parse_error_passive(const std::string& spec, FaultPlan& plan);

}  // namespace llrr::tools
