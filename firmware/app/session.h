#pragma once
// One session exactly as llrr-firmware runs it, callable in-process (the closed-loop tests use
// it directly): the session core (session_core.h) with the simulation plugged in, i.e. the
// plant backend, injected faults and patient torques, the plant's ground truth, the world and
// start pose overrides, and the tests' hooks. Not real-time itself.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "firmware/app/injection.h"
#include "firmware/app/session_core.h"
#include "firmware/loop/control_loop.h"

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

// The core's options (session_core.h) and the simulation's.
struct SessionOptions : SessionCoreOptions {
  std::vector<Injection> injections;
  std::vector<PatientTorque> patient_torques;
  std::string world;  // plant backend: the world file, instead of the board's backend.plant.world
  std::optional<std::array<double, 3>> start_q_deg;  // plant backend: the start pose (model deg)
  bool plots = true;  // llrr-firmware: run llrr-report on out_dir afterwards (PNGs, report.html)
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
  // For tests: the free bytes under out_dir, instead of statvfs (a test cannot fill the disk).
  std::function<std::optional<std::uint64_t>(const std::string& dir)> free_disk_bytes;
};

// Never throws for anything a user can get wrong: those come back as kRefused with a reason.
SessionResult run_session(const SessionOptions& options);

}  // namespace llrr::firmware
