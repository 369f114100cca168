#include "firmware/app/session_core.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <numbers>

#include "firmware/app/robot_backend.h"
#include "firmware/app/option_checks.h"
#include "firmware/app/session_extension.h"
#include "firmware/app/session_records.h"
#include "firmware/app/session_report.h"
#include "firmware/config/rest_pose.h"
#include "firmware/config/session_bounds.h"
#include "firmware/config/stop_bounds.h"
#include "firmware/control/controller_factory.h"
#include "firmware/estimation/joint_estimator.h"
#include "firmware/exercise/exercise.h"
#include "firmware/exercise/exercise_limits.h"
#include "firmware/exercise/exercise_player.h"
#include "firmware/exercise/feasibility.h"
#include "firmware/exercise/posture.h"
#include "firmware/exercise/validation.h"
#include "firmware/loop/control_loop.h"
#include "firmware/loop/monotonic_clock.h"
#include "firmware/loop/realtime_setup.h"
#include "firmware/loop/virtual_clock.h"
#include "firmware/referencing/start_referencing.h"
#include "firmware/safety/enable_refusal.h"
#include "firmware/telemetry/telemetry_writer.h"

namespace llrr::firmware {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// The core's own part of every cycle: the operator's stop signals, then the extension's hook.
// Runs in the cycle: no allocation.
class CoreHook final : public CycleHook {
 public:
  CoreHook(const std::atomic<int>* stop_signals, ControlCycle* cycle) : stop_signals_(stop_signals), cycle_(cycle) {}
  void set_next(CycleHook* next) { next_ = next; }

  void before_cycle(std::uint64_t index, double t_s) noexcept override {
    if (stop_signals_ != nullptr) {
      const int n = stop_signals_->load(std::memory_order_relaxed);
      if (n > 0) cycle_->request_operator_stop(n >= 2);
    }
    if (next_ != nullptr) next_->before_cycle(index, t_s);
  }
  void after_cycle(std::uint64_t index) noexcept override {
    if (next_ != nullptr) next_->after_cycle(index);
  }
  void cycle_done(std::uint64_t index) noexcept override {
    if (next_ != nullptr) next_->cycle_done(index);
  }

 private:
  const std::atomic<int>* stop_signals_;
  ControlCycle* cycle_;
  CycleHook* next_ = nullptr;
};

struct SessionLength {
  double planned_s = 0.0;
  std::string origin;  // what sets it, for messages
};

// Settle + exercise (soft start included), or --duration when it ends the session earlier.
SessionLength session_length(const SessionCoreOptions& o, double settle_s, const ExercisePlayer* player,
                             const std::string& exercise_name) {
  const double planned_s = settle_s + (player != nullptr ? player->duration_s() : 0.0);
  if (o.duration_s > 0.0 && (player == nullptr || o.duration_s < planned_s)) return {o.duration_s, "--duration"};
  return {planned_s, "exercise '" + exercise_name + "' with its soft start and settle"};
}

SessionResult refused(SessionResult r, const std::string& why) {
  r.end = SessionEnd::kRefused;
  r.reason = why;
  return r;
}

// Every controlled stop (soft limit, velocity, tracking, thermal, the operator's, the end of
// the exercise) ends inside the hard limits, braking as hard as the controller's model says
// the actuators can (firmware/config/stop_bounds.h). A search over the hard-limit box: done
// once, before the backend starts, so the drives never wait on it between referencing and
// enabling (in the test VM, under software emulation, that pause outlasted a drive
// emulator's 1 s idle exit).
SoftStopLimits stop_limits_for(const BoardConfig& board, const sim::RobotParams& model) {
  if (!board.limit_aware_stop) return SoftStopLimits{};
  return controlled_stop_limits(model, board.limits, board.controller.caps.torque_max_Nm);
}

ExerciseLimits exercise_limits(const BoardConfig& board, const Posture& posture, const SoftStopLimits& stop_limits) {
  ExerciseLimits l = default_exercise_limits(posture);
  l.stop.limits = stop_limits;
  for (std::size_t j = 0; j < 3; ++j) {
    const JointSafetyLimits& s = board.limits.joints[j];
    l.joint[j].min_rad = s.soft_min_rad;
    l.joint[j].max_rad = s.soft_max_rad;
    // Plan below the supervisor's velocity limit: tracking overshoot must not trip it.
    l.joint[j].max_velocity_rad_s = 0.8 * s.velocity_max_rad_s;
    // The controllers cap the acceleration they feed forward at the board's cap: a plan must fit it.
    const double a_cap = board.controller.caps.acceleration_max_rad_s2[j];
    if (std::isfinite(a_cap)) l.joint[j].max_acceleration_rad_s2 = a_cap;
  }
  return l;
}

// What the drives may be asked for: the board's supply and current limits, the default margins.
DriveFeasibilityLimits drive_feasibility_limits(const BoardConfig& board) {
  DriveFeasibilityLimits l;
  l.supply_V = board.supply_V;
  for (std::size_t j = 0; j < 3; ++j) l.current_max_A[j] = board.limits.joints[j].current_max_A;
  l.torque_max_Nm = board.controller.caps.torque_max_Nm;
  l.winding = board.limits.winding;
  return l;
}

void fill_timing(const CycleStats& s, TimingSummary& t) {
  t.period_p50_us = static_cast<double>(s.period.percentile(0.5)) * 1e-3;
  t.period_p99_us = static_cast<double>(s.period.percentile(0.99)) * 1e-3;
  t.period_max_us = static_cast<double>(s.period.max()) * 1e-3;
  t.compute_p50_us = static_cast<double>(s.compute.percentile(0.5)) * 1e-3;
  t.compute_p99_us = static_cast<double>(s.compute.percentile(0.99)) * 1e-3;
  t.compute_max_us = static_cast<double>(s.compute.max()) * 1e-3;
  t.max_consecutive_overruns = s.max_consecutive_overruns;
  t.missed_slots = s.missed_slots;
  t.max_missed_in_window = s.max_missed_in_window;
  t.dt_clamped_cycles = s.dt_clamped;
}

}  // namespace

const char* session_end_name(SessionEnd e) noexcept {
  switch (e) {
    case SessionEnd::kCompleted: return "completed";
    case SessionEnd::kRefused: return "refused";
    case SessionEnd::kFault: return "fault";
    case SessionEnd::kError: return "error";
    case SessionEnd::kTelemetryLost: return "telemetry-lost";
    case SessionEnd::kStopped: return "stopped";
  }
  return "unknown";
}

SessionResult run_session_core(const SessionCoreOptions& o, SessionExtension* extension) {
  SessionExtension none;
  SessionExtension& ext = extension != nullptr ? *extension : none;
  const std::string warning_prefix = o.program + ": warning: ";
  SessionResult r;
  r.exercise = o.exercise.empty() ? std::string("hold") : o.exercise;
  if (auto why = observe_after_fault_refusal(o.observe_after_fault_s)) return refused(r, *why);
  if (!(o.observe_after_end_s >= 0.0 && o.observe_after_end_s <= 30.0)) {
    return refused(r, "--observe-after-end " + std::to_string(o.observe_after_end_s) + ": must be in [0, 30] s");
  }

  // --- everything that can be refused, before anything is powered ---
  BoardConfig board;
  try {
    board = load_board_config(o.board_path);
    if (!o.controller.empty()) board.controller.type = o.controller;
    ext.edit_board(board);
    if (auto why = inapplicable_option(o, board)) return refused(r, *why);
    if (auto why = ext.inapplicable(board)) return refused(r, *why);
    if (o.guidance_percent) board.controller.impedance.guidance_percent = *o.guidance_percent;
  } catch (const std::exception& e) {
    return refused(r, std::string("board file refused: ") + e.what());
  }
  if (board.backend.type != "socketcan" && !ext.provides_backend(board.backend.type)) {
    return refused(r, board.file + ": backend.type: " + board.backend.type + ": not a backend of " + o.program +
                          ", which runs the robot's SocketCAN backend only (backend.type: socketcan); "
                          "llrr-firmware runs the simulated ones");
  }
  r.board = board.board;
  r.controller = board.controller.type;
  r.backend = board.backend.type;
  ext.describe(board, r);
  r.rate_hz = board.loop.rate_hz;
  r.realtime = o.realtime || board.loop.realtime;
  r.telemetry_ring_capacity = board.telemetry_ring_capacity;

  if (!o.out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(o.out_dir, ec);
    if (ec) return refused(r, "cannot create output directory " + o.out_dir + ": " + ec.message());
  }
  // From here on a refusal still leaves a summary.json behind when there is a directory.
  auto refuse = [&o, &r](const std::string& why) {
    SessionResult out = refused(r, why);
    if (!o.out_dir.empty()) write_session_files(o.out_dir, out);
    return out;
  };

  // Homing: --home only where it applies; a board that needs it is refused without it.
  if (auto why = homing_refusal(board, o.home)) return refuse(*why);

  // The patient: their leg goes into the controller's model, their range and speed caps
  // tighten the board's limits (none on a commissioning board: no patient is attached).
  if (board.commissioning) {
    if (!o.patient_path.empty()) {
      return refuse("--patient " + o.patient_path + ": the board " + board.file +
                    " is commissioning (no patient attached): its model is the robot alone");
    }
  } else {
    try {
      r.patient = o.patient_path.empty() ? reference_patient_profile() : load_patient_profile(o.patient_path);
    } catch (const std::exception& e) {
      return refuse(std::string("patient profile refused: ") + e.what());
    }
    if (auto why = apply_patient_limits(*r.patient, board)) return refuse(*why);
  }
  const sim::RobotParams model = controller_model(board, r.patient ? &*r.patient : nullptr);
  const SoftStopLimits stop_limits = stop_limits_for(board, model);

  std::unique_ptr<JointController> controller;
  try {
    controller = make_controller(board.controller.type, board.controller, model);
  } catch (const std::exception& e) {
    return refuse(std::string("controller refused: ") + e.what());
  }
  std::unique_ptr<hal::RobotHardware> hardware;
  try {
    if (ext.provides_backend(board.backend.type)) hardware = ext.make_backend(board, r.realtime);
    if (!hardware) hardware = make_robot_backend(board, r.realtime);
    hardware = ext.wrap_backend(std::move(hardware), board);
  } catch (const std::exception& e) {
    return refuse(e.what());
  }
  const auto posture = Posture::from_name(board.posture);
  if (!posture) return refuse("unknown posture '" + board.posture + "'");
  std::optional<Exercise> exercise;
  if (!o.exercise.empty()) {
    try {
      exercise = load_exercise(o.exercise);
    } catch (const std::exception& e) {
      return refuse(std::string("exercise refused: ") + e.what());
    }
    r.exercise = exercise->name;
  }

  if (!hardware->start()) return refuse(std::string("backend failed to start: ") + hardware->error());

  VirtualClock vclock;
  MonotonicClock mclock;
  hal::Clock& clock = r.realtime ? static_cast<hal::Clock&>(mclock) : static_cast<hal::Clock&>(vclock);

  // Where the joints are, drives disabled: nothing is planned or enabled before.
  const ReferencingOutcome referencing = reference_joints(board, *hardware, clock, o.home, o.stop_signals);
  r.referencing = ReferencingRecord{referencing.method, referencing.t_s, referencing.ok, referencing.failure,
                                    referencing.failure_joint};
  if (!referencing.ok) {
    hardware->stop();
    if (!referencing.moved) return refuse("not referenced (" + referencing.method + "): " + referencing.why);
    // Homing moved the joints before it failed: a fault, with what the limb really did.
    ext.backend_stopped(board, r);
    const bool stopped = referencing.failure == homing_failure_name(HomingFailure::kOperatorStop);
    r.end = stopped ? SessionEnd::kStopped : SessionEnd::kFault;
    r.reason = (stopped ? "stopped by a signal during homing: " : "homing failed: ") + referencing.why;
    if (!o.out_dir.empty()) write_session_files(o.out_dir, r);
    return r;
  }
  if (o.home && !exercise) {
    // --home alone: the joints are homed, nothing else is asked for.
    hardware->stop();
    ext.backend_stopped(board, r);
    r.end = SessionEnd::kCompleted;
    if (!o.out_dir.empty()) write_session_files(o.out_dir, r);
    return r;
  }
  board.estimator.zero_offset_counts = referencing.zero_offset_counts;
  // The measured pose: the exercise is planned (and checked) from here.
  const hal::Feedback& fb0 = referencing.last;
  std::unique_ptr<ExercisePlayer> player;
  {
    JointEstimator probe(board.estimator);
    probe.reset(fb0);
    const JointState s0 = probe.update(fb0, 1.0 / board.loop.rate_hz);
    if (exercise) {
      try {
        player = make_exercise_player(*exercise, *posture, exercise_limits(board, *posture, stop_limits), s0.q_rad);
      } catch (const std::exception& e) {
        hardware->stop();
        return refuse(std::string("exercise refused: ") + e.what());
      }
    }
  }
  // Before the checks below, whose cost grows with the session's length.
  const SessionLength length = session_length(o, CyclePlan{}.settle_s, player.get(), r.exercise);
  if (auto why = session_length_refusal(board, length.planned_s, length.origin)) {
    hardware->stop();
    return refuse(*why);
  }
  if (player) {
    // A session cut short (--duration) only plays, and so only checks, the plan until then.
    ValidationOptions v;
    FeasibilityOptions f;
    if (o.duration_s > 0.0) v.until_s = f.until_s = o.duration_s;
    f.hold_before_s = CyclePlan{}.settle_s;
    try {
      if (auto why = validate(*player, exercise_limits(board, *posture, stop_limits), v)) throw ExerciseRefused(*why);
      if (auto why = check_drive_feasibility(*player, model, drive_feasibility_limits(board), board.posture, f)) {
        throw ExerciseRefused(*why);
      }
    } catch (const std::exception& e) {
      hardware->stop();
      return refuse(std::string("exercise refused: ") + e.what());
    }
  }

  // Where the session will end: checked with the exercise, before anything is enabled.
  Vec3 rest_pose_rad = Vec3::Zero();
  if (auto why = resolve_rest_pose(board, r.patient ? &*r.patient : nullptr, model, rest_pose_rad)) {
    hardware->stop();
    return refuse("rest pose refused: " + *why);
  }

  Supervisor supervisor;
  JointGeometry geometry = joint_geometry(board);
  geometry.joint_sensors = joint_sensor_geometry(board);
  // Fault 14's coast prediction: the controller's model, and what the board's disabled bridge
  // does (the real drives are configured to match it).
  geometry.coast_model = model;
  geometry.disabled_bridge_brakes = board.backend.plant.disabled_bridge == "brake";
  if (!supervisor.configure(board.limits, geometry)) {
    return refuse("the supervisor refused the board's limits (inconsistent or non-finite)");
  }

  const double period_s = 1.0 / board.loop.rate_hz;
  CyclePlan plan;
  plan.period_s = period_s;
  plan.supply_V = board.supply_V;
  plan.direction = board.encoders.direction;
  plan.duration_s = o.duration_s;
  plan.epilogue_s = o.observe_after_fault_s;
  plan.joint_sensors = geometry.joint_sensors;
  plan.end.enabled = board.session_end.enabled;
  plan.end.rest_pose_rad = rest_pose_rad;
  plan.end.speed_rad_s = board.session_end.speed_rad_s;
  plan.end.lower_time_s = board.session_end.lower_time_s;
  if (board.controller.type == "impedance" && board.controller.impedance.guidance_rate_percent_s > 0.0) {
    plan.end.lead_in_s =
        (100.0 - board.controller.impedance.guidance_percent) / board.controller.impedance.guidance_rate_percent_s;
  }
  plan.observe_after_end_s = o.observe_after_end_s;
  JointEstimator estimator(board.estimator);
  ControlCycle cycle(plan, estimator, *controller, supervisor, player.get());

  // A cap on the session's length, so a lifecycle that never ends cannot run forever.
  const double planned_s = session_length(o, plan.settle_s, player.get(), r.exercise).planned_s;
  if (auto why = ext.event_after_end(planned_s)) {
    hardware->stop();
    return refuse(*why);
  }
  if (auto why = duration_beyond_end(o, planned_s)) {
    std::fprintf(stderr, "%s%s\n", warning_prefix.c_str(), why->c_str());
    r.warnings.push_back(*why);
  }
  // Room for a stop and the observation after a fault, whenever it comes.
  Vec3 soft_lo, soft_hi;
  for (Eigen::Index j = 0; j < 3; ++j) {
    soft_lo[j] = board.limits.joints[static_cast<std::size_t>(j)].soft_min_rad;
    soft_hi[j] = board.limits.joints[static_cast<std::size_t>(j)].soft_max_rad;
  }
  const double cap_s = planned_s + 5.0 + o.observe_after_fault_s +
                       end_sequence_bound_s(plan.end, soft_lo, soft_hi) + o.observe_after_end_s;
  const auto max_cycles = static_cast<std::uint64_t>(std::ceil(cap_s * board.loop.rate_hz));
  if (!o.out_dir.empty()) {
    std::optional<std::uint64_t> free_bytes;
    if (!ext.free_disk_bytes(o.out_dir, free_bytes)) free_bytes = free_disk_bytes(o.out_dir);
    if (auto why = telemetry_space_refusal(o.out_dir, max_cycles, free_bytes)) {
      hardware->stop();
      return refuse(*why);
    }
  }

  std::unique_ptr<TelemetryWriter> telemetry;
  try {
    TelemetryOptions t;
    t.ring_capacity = board.telemetry_ring_capacity;
    if (!o.out_dir.empty()) t.csv_path = (std::filesystem::path(o.out_dir) / "telemetry.csv").string();
    t.keep_in_memory = o.keep_telemetry;
    t.expected_records = o.keep_telemetry ? static_cast<std::size_t>(max_cycles) : 0;
    configure_records(t, board, r.realtime);
    // In real time the writer keeps off the loop's CPU (the loop thread is pinned there).
    if (r.realtime) t.avoid_cpu = board.loop.cpu;
    telemetry = std::make_unique<TelemetryWriter>(t);
  } catch (const std::exception& e) {
    return refuse(e.what());
  }
  r.telemetry_ring_capacity = telemetry->ring_capacity();
  if (r.realtime) {
    if (auto w = ring_sizing_warning(telemetry->ring_capacity(), board.loop.rate_hz)) {
      std::fprintf(stderr, "%s%s\n", warning_prefix.c_str(), w->c_str());
      r.warnings.push_back(*w);
    }
  }
  if (ext.stall_telemetry_consumer()) telemetry->set_paused(true);

  const hal::TimeNs period_ns = static_cast<hal::TimeNs>(std::llround(1e9 * period_s));
  CoreHook hook(o.stop_signals, &cycle);
  LoopOptions lopt;
  lopt.rate_hz = board.loop.rate_hz;
  lopt.max_cycles = max_cycles;
  lopt.overrun_window_cycles = board.limits.overrun_window_cycles;
  ControlLoop loop(lopt, clock, *hardware, cycle, telemetry.get(), &hook);

  // The writer thread starts first so it does not inherit the loop's real-time priority.
  if (const std::string w = telemetry->start(); !w.empty()) {
    std::fprintf(stderr, "%s%s\n", warning_prefix.c_str(), w.c_str());
    r.warnings.push_back(w);
  }
  hook.set_next(ext.cycle_hook(SessionLoopContext{board, supervisor, r.realtime ? nullptr : &vclock, period_ns,
                                                   r.realtime, referencing.method}));
  bool within_cap = false;
  if (r.realtime) {
    // The loop gets a thread of its own, created with SCHED_FIFO on the board's CPU, its stack
    // prefaulted and memory locked before the first cycle; this thread and the writer stay at
    // normal priority elsewhere.
    RealtimeRequest rq;
    rq.fifo_priority = board.loop.fifo_priority;
    rq.cpu = board.loop.cpu;
    const RealtimeReport rep = run_realtime_thread(rq, [&] { within_cap = loop.run(); });
    if (!rep.warning.empty()) {
      std::fprintf(stderr, "%s%s\n", warning_prefix.c_str(), rep.warning.c_str());
      r.warnings.push_back(rep.warning);
    }
  } else {
    within_cap = loop.run();
  }
  const hal::TimeNs end_ns = clock.now();
  hardware->stop();
  if (hal::CanBusReport bus; hardware->can_report(bus)) r.can = bus;
  ext.backend_stopped(board, r);
  telemetry->set_paused(false);
  telemetry->stop();

  // --- report ---
  const CycleStats& st = loop.stats();
  r.cycles = st.cycles;
  r.overruns = st.overruns;
  r.duration_s = static_cast<double>(end_ns - loop.start_ns()) * 1e-9;
  fill_timing(st, r.timing);
  const TrackingStats& tr = cycle.tracking();
  r.tracking_samples = tr.samples;
  for (std::size_t j = 0; j < 3; ++j) {
    r.rms_error_deg[j] =
        tr.samples > 0 ? std::sqrt(tr.sum_sq_error_rad2[j] / static_cast<double>(tr.samples)) * kRadToDeg : 0.0;
    r.max_error_deg[j] = tr.max_abs_error_rad[j] * kRadToDeg;
    r.peak_current_A[j] = tr.peak_abs_current_A[j];
    r.max_abs_angle_deg[j] = tr.max_abs_q_rad[j] * kRadToDeg;
    r.start_step_deg[j] = cycle.start_step_rad()[j] * kRadToDeg;
    r.peak_winding_estimate_C[j] = supervisor.winding(j).peak_C();
  }
  for (std::size_t k = 0; k < supervisor.fault_count(); ++k) {
    const FaultRecord& f = supervisor.faults()[k];
    r.faults.push_back(
        {f.code, f.joint, static_cast<double>(f.t_ns - loop.start_ns()) * 1e-9, f.value, f.category, f.diagnosis});
  }
  r.final_state = supervisor.state();
  r.telemetry_dropped = telemetry->dropped();
  r.telemetry_written = telemetry->written();
  r.telemetry_dropped_intervals = telemetry->dropped_intervals();
  r.fault_window = telemetry->fault_window().records();
  r.fault_windows = telemetry->fault_window().windows();
  r.fault_window_lost = telemetry->fault_window().lost();
  if (o.keep_telemetry) r.telemetry = telemetry->take_records();

  if (!within_cap) {
    r.end = SessionEnd::kError;
    r.reason = "the session did not end within its time cap of " + std::to_string(cap_s) + " s (lifecycle phase " +
               lifecycle_phase_name(cycle.phase()) + ")";
  } else if (cycle.phase() == LifecyclePhase::kDone && cycle.operator_stopped()) {
    r.end = SessionEnd::kStopped;
    r.reason = cycle.operator_powered_off()
                   ? "stopped by a second signal: the drives were powered off at once (stop category 0)"
                   : "stopped by a signal: a controlled stop, then the drives off (stop category 1)";
  } else if (cycle.phase() == LifecyclePhase::kDone) {
    r.end = SessionEnd::kCompleted;
  } else if (cycle.phase() == LifecyclePhase::kFault) {
    r.end = SessionEnd::kFault;
    // The session's own record: the supervisor forgets its first fault on a reset (a probe
    // may reset it in the epilogue).
    const FaultRecord live = supervisor.first_fault();
    const SessionFault f = !r.faults.empty()
                               ? r.faults.front()
                               : SessionFault{live.code, live.joint, static_cast<double>(live.t_ns - loop.start_ns()) * 1e-9,
                                              live.value, live.category, live.diagnosis};
    r.reason = std::string("fault ") + fault_name(f.code) + " (" + std::to_string(static_cast<int>(f.code)) + ")" +
               (f.joint >= 0 ? std::string(" on ") + hal::kJointNames[static_cast<std::size_t>(f.joint)] : "") +
               " at t = " + std::to_string(f.t_s) + " s";
  } else {
    r.end = cycle.phase() == LifecyclePhase::kRefused && r.tracking_samples == 0 ? SessionEnd::kRefused
                                                                                   : SessionEnd::kError;
    r.reason = cycle.failure() != nullptr ? cycle.failure() : "the lifecycle ended early";
    if (cycle.start_refusal().why != EnableRefusal::kNone) {
      r.reason = "drive enable refused: " + describe_enable_block(cycle.start_refusal(), board.limits);
    }
  }
  ext.finish(r);
  note_telemetry_loss(r);
  if (telemetry->write_failed()) {
    note_write_failure(r, telemetry->write_error());
  } else if (!o.out_dir.empty()) {
    r.files.push_back((std::filesystem::path(o.out_dir) / "telemetry.csv").string());
  }
  if (!o.out_dir.empty()) write_session_files(o.out_dir, r);
  return r;
}

}  // namespace llrr::firmware
