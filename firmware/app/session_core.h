#pragma once
// One session of the firmware against the board's backend, built and run in-process: what
// every program that drives the robot shares (llrr-controller on the robot, llrr-firmware on
// the host, which plugs its simulation into it through a SessionExtension). Not real-time
// itself: it builds everything, runs the real-time loop, then reports.
//
//   board file -> backend, estimator, controller, supervisor; exercise -> compiled from the
//   measured pose (refused -> nothing is enabled, nothing moves); loop until the lifecycle
//   ends; telemetry (in memory and/or DIR/telemetry.csv) and summary.json.
//
// The core knows one backend of its own, SocketCAN (the robot's); any other comes from the
// extension (session_extension.h), which is also where simulated faults, ground truth and
// test probes plug in.
#include <array>
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "firmware/app/plant_truth.h"
#include "firmware/config/board_config.h"
#include "firmware/config/patient_profile.h"
#include "firmware/safety/supervisor.h"
#include "firmware/telemetry/telemetry_record.h"
#include "firmware/telemetry/telemetry_writer.h"
#include "hal/robot_hardware.h"

namespace llrr::firmware {

class SessionExtension;

// What every session is asked for: llrr-controller's and llrr-firmware's common options.
struct SessionCoreOptions {
  std::string board_path;          // e.g. LLRR_SOURCE_DIR "/boards/sim/board.yaml"
  std::string exercise;            // built-in name (cpm-knee, gait...) or a YAML file; empty: hold only
  std::string controller;          // pid | computed-torque | impedance; empty: the board's
  std::string patient_path;        // --patient; empty: the built-in reference patient
  double duration_s = 0.0;         // > 0: end the session (soft stop) at this time; 0: the exercise's
  // --observe-after-fault: how long the loop keeps running once FAULT is entered (after a
  // controlled stop: once it is over), the drives as the reaction leaves them (off, or
  // holding), so telemetry and truth show the aftermath. In (0, 30] s; anything else is refused.
  double observe_after_fault_s = 0.2;
  // --observe-after-end: how long the loop keeps running once the drives went off at the end
  // of a session (after the end sequence), so telemetry and truth show what the leg does then.
  // In [0, 30] s; anything else is refused.
  double observe_after_end_s = 0.0;
  std::optional<double> guidance_percent;  // impedance controller only (refused with another one)
  bool realtime = false;           // pace on the monotonic clock (also when the board says so)
  // --home: home the joints against their end stops first (a commissioning board without
  // joint sensors, incremental encoders); with no exercise the session ends after homing.
  bool home = false;
  std::string out_dir;             // empty: no files at all
  bool keep_telemetry = true;      // SessionResult::telemetry holds every record
  // Operator stops received so far (the programs' SIGINT/SIGTERM count), read once per
  // cycle: 1 ends the session with a controlled stop, 2 or more power the drives off at once.
  const std::atomic<int>* stop_signals = nullptr;
  // Prefix of the warnings printed to stderr (the program's name).
  std::string program = "llrr-firmware";
};

enum class SessionEnd : std::uint8_t {
  kCompleted = 0,  // ran as planned, drives disabled at the end: exit 0
  kRefused = 1,    // never enabled: bad board, exercise, controller, arguments...: exit 1
  kFault = 2,      // a latched fault ended it: exit 2
  kError = 3,      // anything else (time cap, an output that could not be written): exit 3
  kStopped = 4,    // an operator's stop (SIGINT/SIGTERM) ended it: exit 4
  kTelemetryLost = 5,  // ran as planned, but telemetry records were lost: exit 5
};
const char* session_end_name(SessionEnd e) noexcept;

struct SessionFault {
  FaultCode code = FaultCode::kNone;
  int joint = -1;  // 0..2 or -1
  double t_s = 0.0;
  double value = 0.0;
  StopCategory category = StopCategory::k0;  // the reaction applied (FaultRecord::category)
  ChannelDiagnosis diagnosis = ChannelDiagnosis::kNotApplicable;  // codes 21/24/25, joint sensors
};

struct InjectionOutcome {
  std::string spec;
  std::optional<double> t_inject_s;  // when it was applied (the first cycle at or after T)
  std::optional<double> t_detect_s;  // first fault recorded at or after t_inject_s
};

struct TimingSummary {
  double period_p50_us = 0, period_p99_us = 0, period_max_us = 0;   // on the loop's clock
  double compute_p50_us = 0, compute_p99_us = 0, compute_max_us = 0;  // host time, read..write
  int max_consecutive_overruns = 0;     // missed start times in a row, at most
  std::uint64_t missed_slots = 0;       // start times missed in all (a stall through k: k)
  std::int64_t max_missed_in_window = 0;  // the overrun window's peak (loop.overrun_window_cycles)
  std::uint64_t dt_clamped_cycles = 0;  // cycles whose measured period was clamped to [T/2, 2T]
};

// How the joints were referenced before the session (firmware/referencing/start_referencing.h).
struct ReferencingRecord {
  std::string method;  // joint-sensor | absolute | homing
  double t_s = 0.0;    // from the first feedback read, before the loop's t = 0
  bool ok = false;
  std::string failure;  // homing: what ended it (homing-travel-limit, ...); empty: none
  int failure_joint = -1;
};

struct SessionResult {
  SessionEnd end = SessionEnd::kError;
  std::string reason;  // empty when completed
  std::string board, exercise, controller, backend;
  SafetyState final_state = SafetyState::kDisabled;
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  double duration_s = 0.0;  // loop time of the last cycle
  double rate_hz = 0.0;
  bool realtime = false;
  std::array<double, 3> rms_error_deg{};  // over RUNNING and STOPPING cycles
  std::array<double, 3> max_error_deg{};
  std::array<double, 3> peak_current_A{};     // |measured|, whole session
  std::array<double, 3> max_abs_angle_deg{};  // |estimated model angle|, whole session
  std::uint64_t tracking_samples = 0;
  // Largest change of the reference between two cycles in the session's first second, per
  // joint: a start without a jump keeps it to what the limb moves in one period.
  std::array<double, 3> start_step_deg{};
  // The firmware's winding temperature estimate (from measured current), its peak per motor.
  std::array<double, 3> peak_winding_estimate_C{};
  std::optional<PatientProfile> patient;        // the profile used (none: commissioning board)
  std::optional<ReferencingRecord> referencing;  // once the session got that far
  std::vector<SessionFault> faults;
  // Filled by a simulation extension (none on the robot): its injected faults, the world it
  // simulates (empty: none) and the plant's ground truth, read after the loop has ended.
  std::vector<InjectionOutcome> injections;
  std::string world;
  std::optional<PlantTruth> truth;
  TimingSummary timing;
  // The backend's bus counters (RobotHardware::can_report()); none for a backend without a bus.
  std::optional<hal::CanBusReport> can;
  std::uint64_t telemetry_dropped = 0;
  std::uint64_t telemetry_written = 0;
  std::size_t telemetry_ring_capacity = 0;
  std::vector<DropInterval> telemetry_dropped_intervals;  // when records were lost, in loop time
  std::vector<TelemetryRecord> telemetry;  // when keep_telemetry
  // The records around every fault (firmware/telemetry/fault_window.h), whatever the ring
  // dropped; DIR/fault_windows.csv. Windows as [t_first_s, t_last_s].
  std::vector<TelemetryRecord> fault_window;
  std::vector<std::pair<double, double>> fault_windows;
  std::uint64_t fault_window_lost = 0;
  std::vector<std::string> warnings;       // printed once to stderr as they happen, too
  std::vector<std::string> files;          // written into out_dir

  int exit_code() const noexcept { return static_cast<int>(end); }
};

// Never throws for anything a user can get wrong: those come back as kRefused with a reason.
// `extension` (may be null: the SocketCAN backend alone) is used for the whole call.
SessionResult run_session_core(const SessionCoreOptions& options, SessionExtension* extension);

}  // namespace llrr::firmware
