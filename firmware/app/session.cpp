#include "firmware/app/session.h"

#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <numbers>

#include "firmware/app/backend_factory.h"
#include "firmware/app/option_checks.h"
#include "firmware/app/session_records.h"
#include "firmware/app/session_report.h"
#include "firmware/config/session_bounds.h"
#include "firmware/control/controller_factory.h"
#include "firmware/estimation/joint_estimator.h"
#include "firmware/exercise/exercise.h"
#include "firmware/exercise/exercise_limits.h"
#include "firmware/exercise/exercise_player.h"
#include "firmware/exercise/feasibility.h"
#include "firmware/exercise/posture.h"
#include "firmware/exercise/validation.h"
#include "firmware/loop/monotonic_clock.h"
#include "firmware/loop/realtime_setup.h"
#include "firmware/loop/virtual_clock.h"
#include "firmware/referencing/start_referencing.h"
#include "firmware/safety/enable_refusal.h"
#include "firmware/telemetry/telemetry_writer.h"

namespace llrr::firmware {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kEncoderJumpRad = 10.0 * std::numbers::pi / 180.0;

// Applies the injections and patient torques at their times, and charges the stalls of
// `overruns:N@T`. Runs in the cycle: only pre-sized storage, no allocation.
class SessionHook final : public CycleHook {
 public:
  SessionHook(const SessionOptions& o, const BoardConfig& board, hal::PlantHardware* plant, VirtualClock* vclock,
              hal::TimeNs period_ns, Supervisor* supervisor, ControlCycle* cycle)
      : board_(board), plant_(plant), vclock_(vclock), period_ns_(period_ns), user_(o.test_hook),
        probe_(o.probe), supervisor_(supervisor), cycle_(cycle), stop_signals_(o.stop_signals) {
    for (const Injection& i : o.injections) injections_.push_back({i, false, 0.0});
    for (const PatientTorque& p : o.patient_torques) torques_.push_back({p, false});
  }

  void before_cycle(std::uint64_t index, double t_s) noexcept override {
    t_s_ = t_s;
    if (stop_signals_ != nullptr) {
      const int n = stop_signals_->load(std::memory_order_relaxed);
      if (n > 0) cycle_->request_operator_stop(n >= 2);
    }
    if (user_ != nullptr) user_->before_cycle(index, t_s);
    for (auto& p : injections_) {
      if (p.applied || t_s + 1e-9 < p.injection.t_s) continue;
      p.applied = true;
      p.t_applied_s = t_s;
      apply(p.injection);
    }
    for (auto& p : torques_) {
      if (p.applied || t_s + 1e-9 < p.torque.t_s) continue;
      p.applied = true;
      if (plant_ != nullptr) plant_->set_external_torque(static_cast<std::size_t>(p.torque.joint), p.torque.torque_Nm);
    }
  }

  void after_cycle(std::uint64_t index) noexcept override {
    if (stall_cycles_ > 0 || long_stall_ns_ > 0) {
      const hal::TimeNs stall = long_stall_ns_ > 0 ? long_stall_ns_ : period_ns_ + period_ns_ / 2;
      if (long_stall_ns_ > 0) {
        long_stall_ns_ = 0;
      } else {
        --stall_cycles_;
      }
      if (vclock_ != nullptr) {
        vclock_->advance(stall);
      } else {
        const hal::TimeNs until = wall_.now() + stall;
        while (wall_.now() < until) {
        }
      }
    }
    if (user_ != nullptr) user_->after_cycle(index);
  }

  void cycle_done(std::uint64_t index) noexcept override {
    if (user_ != nullptr) user_->cycle_done(index);
    if (probe_ != nullptr) probe_->cycle_done(index, t_s_, *supervisor_, plant_);
  }

  struct Pending {
    Injection injection;
    bool applied;
    double t_applied_s;
  };
  const std::vector<Pending>& injections() const { return injections_; }

 private:
  void apply(const Injection& i) noexcept {
    const auto j = static_cast<std::size_t>(i.joint);
    switch (i.kind) {
      case InjectionKind::kEncoderJump: {
        const double per_rad = static_cast<double>(board_.encoders.counts_per_motor_rev) *
                               board_.robot.drives[j].gear_ratio / (2.0 * std::numbers::pi);
        plant_->inject_encoder_offset(j, static_cast<std::int32_t>(std::lround(kEncoderJumpRad * per_rad)));
        break;
      }
      case InjectionKind::kEncoderFreeze: plant_->freeze_encoder(j, true); break;
      case InjectionKind::kDriveFault: plant_->set_drive_fault(j, hal::drive_fault::kInternal); break;
      case InjectionKind::kOvercurrent:
        plant_->force_current_reading(j, 1.5 * board_.limits.joints[j].current_max_A);
        break;
      case InjectionKind::kEstop: plant_->set_estop(true); break;
      case InjectionKind::kOverruns: stall_cycles_ += i.count; break;
      case InjectionKind::kStall: long_stall_ns_ = static_cast<hal::TimeNs>(std::llround(i.value_deg * 1e6)); break;
      case InjectionKind::kJointSensorStuck: plant_->joint_sensor_stuck(j); break;
      case InjectionKind::kJointSensorJump: plant_->joint_sensor_jump(j, i.value_deg / kRadToDeg); break;
      case InjectionKind::kJointSensorNoise:
        plant_->joint_sensor_noise_burst(j, i.value_deg / kRadToDeg, i.duration_s);
        break;
    }
  }

  struct PendingTorque {
    PatientTorque torque;
    bool applied;
  };
  const BoardConfig& board_;
  hal::PlantHardware* plant_;
  VirtualClock* vclock_;
  hal::TimeNs period_ns_;
  CycleHook* user_;
  SessionProbe* probe_;
  Supervisor* supervisor_;
  ControlCycle* cycle_;
  const std::atomic<int>* stop_signals_;
  double t_s_ = 0.0;  // this cycle's loop time, for the probe
  MonotonicClock wall_;
  std::vector<Pending> injections_;
  std::vector<PendingTorque> torques_;
  int stall_cycles_ = 0;
  hal::TimeNs long_stall_ns_ = 0;  // stall:MS@T, once
};

struct SessionLength {
  double planned_s = 0.0;
  std::string origin;  // what sets it, for messages
};

// Settle + exercise (soft start included), or --duration when it ends the session earlier.
SessionLength session_length(const SessionOptions& o, double settle_s, const ExercisePlayer* player,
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

ExerciseLimits exercise_limits(const BoardConfig& board, const Posture& posture) {
  ExerciseLimits l = default_exercise_limits(posture);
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

SessionResult run_session(const SessionOptions& o) {
  SessionResult r;
  r.exercise = o.exercise.empty() ? std::string("hold") : o.exercise;
  if (auto why = observe_after_fault_refusal(o.observe_after_fault_s)) return refused(r, *why);

  // --- everything that can be refused, before anything is powered ---
  BoardConfig board;
  try {
    board = load_board_config(o.board_path);
    if (!o.controller.empty()) board.controller.type = o.controller;
    apply_plant_options(o.world, o.start_q_deg, board.backend.plant);
    if (o.edit_board) o.edit_board(board);
    if (auto why = inapplicable_option(o, board)) return refused(r, *why);
    if (o.guidance_percent) board.controller.impedance.guidance_percent = *o.guidance_percent;
  } catch (const std::exception& e) {
    return refused(r, std::string("board file refused: ") + e.what());
  }
  r.board = board.board;
  r.controller = board.controller.type;
  r.backend = board.backend.type;
  if (board.backend.type == "plant") r.world = board.backend.plant.world;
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

  std::unique_ptr<JointController> controller;
  try {
    controller = make_controller(board.controller.type, board.controller, model);
  } catch (const std::exception& e) {
    return refuse(std::string("controller refused: ") + e.what());
  }
  Backend backend;
  try {
    backend = make_backend(board, r.realtime);
    if (o.wrap_backend) backend.hardware = o.wrap_backend(std::move(backend.hardware), board);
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

  if (!backend.hardware->start()) return refuse(std::string("backend failed to start: ") + backend.hardware->error());

  VirtualClock vclock;
  MonotonicClock mclock;
  hal::Clock& clock = r.realtime ? static_cast<hal::Clock&>(mclock) : static_cast<hal::Clock&>(vclock);

  // Where the joints are, drives disabled: nothing is planned or enabled before.
  const ReferencingOutcome referencing = reference_joints(board, *backend.hardware, clock, o.home, o.stop_signals);
  r.referencing = ReferencingRecord{referencing.method, referencing.t_s, referencing.ok, referencing.failure,
                                    referencing.failure_joint};
  if (!referencing.ok) {
    backend.hardware->stop();
    if (!referencing.moved) return refuse("not referenced (" + referencing.method + "): " + referencing.why);
    // Homing moved the joints before it failed: a fault, with what the limb really did.
    if (backend.plant != nullptr) r.truth = plant_truth(*backend.plant, &board.limits);
    const bool stopped = referencing.failure == homing_failure_name(HomingFailure::kOperatorStop);
    r.end = stopped ? SessionEnd::kStopped : SessionEnd::kFault;
    r.reason = (stopped ? "stopped by a signal during homing: " : "homing failed: ") + referencing.why;
    if (!o.out_dir.empty()) write_session_files(o.out_dir, r);
    return r;
  }
  if (o.home && !exercise) {
    // --home alone: the joints are homed, nothing else is asked for.
    backend.hardware->stop();
    if (backend.plant != nullptr) r.truth = plant_truth(*backend.plant, &board.limits);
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
        player = make_exercise_player(*exercise, *posture, exercise_limits(board, *posture), s0.q_rad);
      } catch (const std::exception& e) {
        backend.hardware->stop();
        return refuse(std::string("exercise refused: ") + e.what());
      }
    }
  }
  // Before the checks below, whose cost grows with the session's length.
  const SessionLength length = session_length(o, CyclePlan{}.settle_s, player.get(), r.exercise);
  if (auto why = session_length_refusal(board, length.planned_s, length.origin)) {
    backend.hardware->stop();
    return refuse(*why);
  }
  if (player) {
    // A session cut short (--duration) only plays, and so only checks, the plan until then.
    ValidationOptions v;
    FeasibilityOptions f;
    if (o.duration_s > 0.0) v.until_s = f.until_s = o.duration_s;
    f.hold_before_s = CyclePlan{}.settle_s;
    try {
      if (auto why = validate(*player, exercise_limits(board, *posture), v)) throw ExerciseRefused(*why);
      if (auto why = check_drive_feasibility(*player, model, drive_feasibility_limits(board), board.posture, f)) {
        throw ExerciseRefused(*why);
      }
    } catch (const std::exception& e) {
      backend.hardware->stop();
      return refuse(std::string("exercise refused: ") + e.what());
    }
  }

  Supervisor supervisor;
  JointGeometry geometry = joint_geometry(board);
  geometry.joint_sensors = joint_sensor_geometry(board);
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
  JointEstimator estimator(board.estimator);
  ControlCycle cycle(plan, estimator, *controller, supervisor, player.get());

  // A cap on the session's length, so a lifecycle that never ends cannot run forever.
  const double planned_s = session_length(o, plan.settle_s, player.get(), r.exercise).planned_s;
  if (auto why = event_after_end(o, planned_s)) {
    backend.hardware->stop();
    return refuse(*why);
  }
  if (auto why = duration_beyond_end(o, planned_s)) {
    std::fprintf(stderr, "llrr-firmware: warning: %s\n", why->c_str());
    r.warnings.push_back(*why);
  }
  // Room for a stop and the observation after a fault, whenever it comes.
  const double cap_s = planned_s + 5.0 + o.observe_after_fault_s;
  const auto max_cycles = static_cast<std::uint64_t>(std::ceil(cap_s * board.loop.rate_hz));
  if (!o.out_dir.empty()) {
    const auto free_bytes = o.free_disk_bytes ? o.free_disk_bytes(o.out_dir) : free_disk_bytes(o.out_dir);
    if (auto why = telemetry_space_refusal(o.out_dir, max_cycles, free_bytes)) {
      backend.hardware->stop();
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
    telemetry = std::make_unique<TelemetryWriter>(t);
  } catch (const std::exception& e) {
    return refuse(e.what());
  }
  r.telemetry_ring_capacity = telemetry->ring_capacity();
  if (r.realtime) {
    if (auto w = ring_sizing_warning(telemetry->ring_capacity(), board.loop.rate_hz)) {
      std::fprintf(stderr, "llrr-firmware: warning: %s\n", w->c_str());
      r.warnings.push_back(*w);
    }
  }
  if (o.stall_telemetry_consumer) telemetry->set_paused(true);

  const hal::TimeNs period_ns = static_cast<hal::TimeNs>(std::llround(1e9 * period_s));
  SessionHook hook(o, board, backend.plant, r.realtime ? nullptr : &vclock, period_ns, &supervisor, &cycle);
  LoopOptions lopt;
  lopt.rate_hz = board.loop.rate_hz;
  lopt.max_cycles = max_cycles;
  lopt.overrun_window_cycles = board.limits.overrun_window_cycles;
  ControlLoop loop(lopt, clock, *backend.hardware, cycle, telemetry.get(), &hook);

  // The writer thread starts first so it does not inherit the loop's real-time priority.
  if (const std::string w = telemetry->start(); !w.empty()) {
    std::fprintf(stderr, "llrr-firmware: warning: %s\n", w.c_str());
    r.warnings.push_back(w);
  }
  // On the real clock, setting up took real time that the simulated limb would have spent
  // falling with its drives off; put the simulated limb back at rest so the session starts
  // where the exercise was planned from (the plant's time origin is the loop's first read).
  // Not after homing: the restart would put the encoders back to their power-up counts.
  if (backend.plant != nullptr && r.realtime && referencing.method != "homing") backend.plant->start();
  if (r.realtime) {
    RealtimeRequest rq;
    rq.fifo_priority = board.loop.fifo_priority;
    rq.cpu = board.loop.cpu;
    const RealtimeReport rep = apply_realtime(rq);
    if (!rep.warning.empty()) {
      std::fprintf(stderr, "llrr-firmware: warning: %s\n", rep.warning.c_str());
      r.warnings.push_back(rep.warning);
    }
  }
  if (o.probe != nullptr) o.probe->before_first_cycle(backend.plant);
  const bool within_cap = loop.run();
  const hal::TimeNs end_ns = clock.now();
  backend.hardware->stop();
  if (hal::CanBusReport bus; backend.hardware->can_report(bus)) r.can = bus;
  if (backend.plant != nullptr) r.truth = plant_truth(*backend.plant, &board.limits);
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
    r.faults.push_back({f.code, f.joint, static_cast<double>(f.t_ns - loop.start_ns()) * 1e-9, f.value});
  }
  for (const auto& p : hook.injections()) {
    InjectionOutcome out;
    out.spec = p.injection.spec;
    if (p.applied) {
      out.t_inject_s = p.t_applied_s;
      for (const SessionFault& f : r.faults) {
        if (f.t_s + 1e-9 >= p.t_applied_s) {
          out.t_detect_s = f.t_s;
          break;
        }
      }
    }
    r.injections.push_back(out);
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
                               : SessionFault{live.code, live.joint, static_cast<double>(live.t_ns - loop.start_ns()) * 1e-9, live.value};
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
