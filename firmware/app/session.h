#pragma once
// One session of the firmware against a backend, exactly as llrr-firmware runs it, callable
// in-process (the closed-loop tests use it directly). Not real-time itself: it builds
// everything, runs the real-time loop, then reports.
//
//   board file -> backend, estimator, controller, supervisor; exercise -> compiled from the
//   measured pose (refused -> nothing is enabled, nothing moves); loop until the lifecycle
//   ends; telemetry (in memory and/or DIR/telemetry.csv) and summary.json.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "firmware/app/injection.h"
#include "firmware/app/plant_truth.h"
#include "firmware/config/board_config.h"
#include "firmware/config/patient_profile.h"
#include "firmware/loop/control_loop.h"
#include "firmware/safety/supervisor.h"
#include "firmware/telemetry/telemetry_record.h"
#include "firmware/telemetry/telemetry_writer.h"

namespace llrr::hal {
class PlantHardware;
}  // namespace llrr::hal

namespace llrr::firmware {

// For tests (the closed-loop fault tests): sees the session's supervisor and, on the
// plant backend (else null), the plant: ground truth, and its hooks to end an injected
// condition. Called at the end of every cycle, on the loop thread between cycles, so it may
// issue supervisor requests (reset()). Real-time rules apply.
class SessionProbe {
 public:
  virtual ~SessionProbe() = default;
  virtual void cycle_done(std::uint64_t index, double t_s, Supervisor& supervisor,
                          hal::PlantHardware* plant) noexcept = 0;
  // Once, just before the loop's first cycle (plant backend only, else null).
  virtual void before_first_cycle(hal::PlantHardware* /*plant*/) noexcept {}
};

struct SessionOptions {
  std::string board_path;          // e.g. LLRR_SOURCE_DIR "/boards/sim/board.yaml"
  std::string exercise;            // built-in name (cpm-knee, gait...) or a YAML file; empty: hold only
  std::string controller;          // pid | computed-torque | impedance; empty: the board's
  std::string patient_path;        // --patient; empty: the built-in reference patient
  double duration_s = 0.0;         // > 0: end the session (soft stop) at this time; 0: the exercise's
  // --observe-after-fault: how long the loop keeps running once FAULT is entered (after a
  // controlled stop: once it is over), the drives as the reaction leaves them (off, or
  // holding), so telemetry and truth show the aftermath. In (0, 30] s; anything else is refused.
  double observe_after_fault_s = 0.2;
  std::optional<double> guidance_percent;  // impedance controller only (refused with another one)
  bool realtime = false;           // pace on the monotonic clock (also when the board says so)
  std::vector<Injection> injections;
  std::vector<PatientTorque> patient_torques;
  std::string world;  // plant backend: the world file, instead of the board's backend.plant.world
  std::optional<std::array<double, 3>> start_q_deg;  // plant backend: the start pose (model deg)
  // --home: home the joints against their end stops first (a commissioning board without
  // joint sensors, incremental encoders); with no exercise the session ends after homing.
  bool home = false;
  std::string out_dir;             // empty: no files at all
  bool plots = true;               // llrr-firmware: run llrr-report on out_dir afterwards (PNGs, report.html)
  bool keep_telemetry = true;      // SessionResult::telemetry holds every record
  // For tests: edit the loaded board before anything is built (gains, limits, ring size...).
  std::function<void(BoardConfig&)> edit_board;
  // For tests: called inside every cycle (real-time rules apply), after the session's own hook.
  CycleHook* test_hook = nullptr;
  // For tests: ground truth and the supervisor, after every cycle (see SessionProbe).
  SessionProbe* probe = nullptr;
  // For tests: the telemetry consumer takes nothing until the loop has ended. A full ring
  // then drops records even in virtual time (waiting for a paused consumer would never end).
  bool stall_telemetry_consumer = false;
  // For tests: wraps the backend the board made (e.g. a world with joint sensors and
  // incremental encoders around the plant); the wrapper owns the backend it is given.
  std::function<std::unique_ptr<hal::RobotHardware>(std::unique_ptr<hal::RobotHardware>, const BoardConfig&)>
      wrap_backend;
  // Operator stops received so far (llrr-firmware's SIGINT/SIGTERM count), read once per
  // cycle: 1 ends the session with a controlled stop, 2 or more power the drives off at once.
  const std::atomic<int>* stop_signals = nullptr;
  // For tests: the free bytes under out_dir, instead of statvfs (a test cannot fill the disk).
  std::function<std::optional<std::uint64_t>(const std::string& dir)> free_disk_bytes;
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
  std::vector<InjectionOutcome> injections;
  std::string world;                // plant backend: the world file simulated (empty: none)
  std::optional<PlantTruth> truth;  // plant backend: read after the loop has ended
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
SessionResult run_session(const SessionOptions& options);

}  // namespace llrr::firmware
