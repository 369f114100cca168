// llrr-firmware's session: the core with the simulation extension plugged in.
#include <cmath>
#include <numbers>

#include "firmware/app/backend_factory.h"
#include "firmware/app/plant_truth.h"
#include "firmware/app/session.h"
#include "firmware/app/session_extension.h"
#include "firmware/loop/monotonic_clock.h"
#include "firmware/loop/virtual_clock.h"
#include "hal/angle_counts.h"
#include "sim/cli/number_text.h"

namespace llrr::firmware {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;
constexpr double kEncoderJumpRad = 10.0 * std::numbers::pi / 180.0;

std::string seconds(double t_s) { return cli::number_g(t_s) + " s"; }

bool acts_on_the_plant(InjectionKind k) { return k != InjectionKind::kOverruns && k != InjectionKind::kStall; }

bool acts_on_a_joint_sensor(InjectionKind k) {
  return k == InjectionKind::kJointSensorStuck || k == InjectionKind::kJointSensorJump ||
         k == InjectionKind::kJointSensorNoise;
}

// Applies the injections and patient torques at their times, and charges the stalls of
// `overruns:N@T`. Runs in the cycle: only pre-sized storage, no allocation.
class SessionHook final : public CycleHook {
 public:
  SessionHook(const SessionOptions& o, const BoardConfig& board, hal::PlantHardware* plant, VirtualClock* vclock,
              hal::TimeNs period_ns, Supervisor* supervisor)
      : board_(board), plant_(plant), vclock_(vclock), period_ns_(period_ns), user_(o.test_hook), probe_(o.probe),
        supervisor_(supervisor) {
    for (const Injection& i : o.injections) injections_.push_back({i, false, 0.0});
    for (const PatientTorque& p : o.patient_torques) torques_.push_back({p, false});
  }

  void before_cycle(std::uint64_t index, double t_s) noexcept override {
    t_s_ = t_s;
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
        const double per_rad = hal::encoder_counts_per_joint_rad(
            static_cast<double>(board_.encoders.counts_per_motor_rev), board_.robot.drives[j].gear_ratio);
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
  double t_s_ = 0.0;  // this cycle's loop time, for the probe
  MonotonicClock wall_;
  std::vector<Pending> injections_;
  std::vector<PendingTorque> torques_;
  int stall_cycles_ = 0;
  hal::TimeNs long_stall_ns_ = 0;  // stall:MS@T, once
};

// The simulation: the plant backend and everything that acts on it, from SessionOptions.
class SimulationExtension final : public SessionExtension {
 public:
  explicit SimulationExtension(const SessionOptions& o) : o_(o) {}

  void edit_board(BoardConfig& board) override {
    apply_plant_options(o_.world, o_.start_q_deg, board.backend.plant);
    if (o_.edit_board) o_.edit_board(board);
  }

  // On a backend other than the plant, --world, --start-q-deg, --patient-torque and every
  // --inject fault except overruns:N and stall:MS (those act on the simulated plant); on the
  // plant without a world, the joint-sensor faults (it has none).
  std::optional<std::string> inapplicable(const BoardConfig& board) const override {
    if (board.backend.type == "plant") {
      if (!board.backend.plant.world.empty()) return std::nullopt;
      for (const Injection& i : o_.injections) {
        if (acts_on_a_joint_sensor(i.kind)) {
          return "--inject " + i.spec + " needs a world with joint sensors (board " + board.file +
                 " names no backend.plant.world); add --world FILE, e.g. boards/sim/worlds/nominal.yaml";
        }
      }
      return std::nullopt;
    }
    const std::string where = " needs the plant backend (board " + board.file + " has backend.type: " +
                              board.backend.type + "); on a bench, llrr-drive-emu injects drive-side faults";
    if (!o_.world.empty()) return "--world " + o_.world + where + " (llrr-drive-emu --world sets the bench's world)";
    if (o_.start_q_deg) return "--start-q-deg" + where;
    for (const Injection& i : o_.injections) {
      if (acts_on_the_plant(i.kind)) return "--inject " + i.spec + where + " (only overruns:N@T applies here)";
    }
    if (!o_.patient_torques.empty()) return "--patient-torque " + o_.patient_torques.front().spec + where;
    return std::nullopt;
  }

  void describe(const BoardConfig& board, SessionResult& r) const override {
    if (board.backend.type == "plant") r.world = board.backend.plant.world;
  }

  bool provides_backend(const std::string& type) const override { return type == "plant"; }

  std::unique_ptr<hal::RobotHardware> make_backend(const BoardConfig& board, bool loop_on_wall_clock) override {
    Backend b = firmware::make_backend(board, loop_on_wall_clock);
    plant_ = b.plant;
    return std::move(b.hardware);
  }

  std::unique_ptr<hal::RobotHardware> wrap_backend(std::unique_ptr<hal::RobotHardware> hardware,
                                                   const BoardConfig& board) override {
    return o_.wrap_backend ? o_.wrap_backend(std::move(hardware), board) : std::move(hardware);
  }

  // An --inject or --patient-torque time after the session's planned end (settle + exercise,
  // or --duration when shorter): it would never be applied.
  std::optional<std::string> event_after_end(double planned_end_s) const override {
    const bool by_duration = o_.duration_s > 0.0 && o_.duration_s == planned_end_s;
    const std::string end = " is after the session's planned end at " + seconds(planned_end_s) +
                            (by_duration ? " (--duration)" : " (settle and exercise)") + ": it would never be applied";
    // The hook applies an event on the first cycle at or after its time, with this slack.
    constexpr double kSlack_s = 1e-9;
    for (const Injection& i : o_.injections) {
      if (i.t_s > planned_end_s + kSlack_s) return "--inject " + i.spec + ": time " + seconds(i.t_s) + end;
    }
    for (const PatientTorque& p : o_.patient_torques) {
      if (p.t_s > planned_end_s + kSlack_s) return "--patient-torque " + p.spec + ": time " + seconds(p.t_s) + end;
    }
    return std::nullopt;
  }

  bool free_disk_bytes(const std::string& dir, std::optional<std::uint64_t>& bytes) const override {
    if (!o_.free_disk_bytes) return false;
    bytes = o_.free_disk_bytes(dir);
    return true;
  }

  bool stall_telemetry_consumer() const override { return o_.stall_telemetry_consumer; }

  CycleHook* cycle_hook(const SessionLoopContext& c) override {
    // On the real clock, setting up took real time that the simulated limb would have spent
    // falling with its drives off; put the simulated limb back at rest so the session starts
    // where the exercise was planned from (the plant's time origin is the loop's first read).
    // Not after homing: the restart would put the encoders back to their power-up counts.
    if (plant_ != nullptr && c.realtime && c.referencing_method != "homing") plant_->start();
    hook_ = std::make_unique<SessionHook>(o_, c.board, plant_, c.virtual_clock, c.period_ns, &c.supervisor);
    if (o_.probe != nullptr) o_.probe->before_first_cycle(plant_);
    return hook_.get();
  }

  void backend_stopped(const BoardConfig& board, SessionResult& r) override {
    if (plant_ != nullptr) r.truth = plant_truth(*plant_, &board.limits);
  }

  void finish(SessionResult& r) override {
    if (!hook_) return;
    for (const auto& p : hook_->injections()) {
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
  }

 private:
  const SessionOptions& o_;
  hal::PlantHardware* plant_ = nullptr;  // set when the backend is the plant
  std::unique_ptr<SessionHook> hook_;
};

}  // namespace

SessionResult run_session(const SessionOptions& options) {
  SimulationExtension simulation(options);
  return run_session_core(options, &simulation);
}

}  // namespace llrr::firmware
