#pragma once
// What a program plugs into the session core (session_core.h) beyond the robot's own
// SocketCAN backend: llrr-firmware's simulation (the plant backend, injected faults, patient
// torques, ground truth) and the tests' probes. The robot program passes none, so none of that
// is in it. Every call but cycle_hook()'s hook is made outside the loop (not real-time); each
// default does nothing.
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "firmware/config/board_config.h"
#include "hal/robot_hardware.h"

namespace llrr::hal {
class Clock;
}  // namespace llrr::hal

namespace llrr::firmware {

class CycleHook;
class Supervisor;
class VirtualClock;
struct SessionResult;

// What the extension may use once the session is built, before the loop's first cycle.
struct SessionLoopContext {
  const BoardConfig& board;  // as loaded and edited, referencing applied
  Supervisor& supervisor;
  VirtualClock* virtual_clock;  // the loop's clock in virtual time; null on the monotonic one
  std::int64_t period_ns;
  bool realtime;
  const std::string& referencing_method;  // joint-sensor | absolute | homing
};

class SessionExtension {
 public:
  virtual ~SessionExtension() = default;

  // The board as loaded (and --controller applied), before anything is checked or built:
  // the extension's own settings go in here. May throw: refused as the board file.
  virtual void edit_board(BoardConfig& /*board*/) {}
  // One of the extension's options that cannot apply to this board, as the refusal's text.
  virtual std::optional<std::string> inapplicable(const BoardConfig& /*board*/) const { return std::nullopt; }
  // The board is accepted: what the extension adds to the result from it (e.g. the world).
  virtual void describe(const BoardConfig& /*board*/, SessionResult& /*r*/) const {}
  // Whether it builds this backend.type (the core builds socketcan itself).
  virtual bool provides_backend(const std::string& /*type*/) const { return false; }
  // The backend for the board: one of provides_backend()'s types, or null for the core's.
  // `loop_on_wall_clock`: the session runs on the monotonic clock. May throw: refused.
  virtual std::unique_ptr<hal::RobotHardware> make_backend(const BoardConfig& /*board*/, bool /*loop_on_wall_clock*/) {
    return nullptr;
  }
  // The backend the core (or make_backend) built, to wrap; owns what it is given.
  virtual std::unique_ptr<hal::RobotHardware> wrap_backend(std::unique_ptr<hal::RobotHardware> hardware,
                                                           const BoardConfig& /*board*/) {
    return hardware;
  }
  // An event of the extension planned after the session's end (it would never happen).
  virtual std::optional<std::string> event_after_end(double /*planned_end_s*/) const { return std::nullopt; }
  // The free bytes under the output directory, instead of statvfs (none: ask statvfs).
  virtual bool free_disk_bytes(const std::string& /*dir*/, std::optional<std::uint64_t>& /*bytes*/) const {
    return false;
  }
  // The telemetry consumer takes nothing until the loop has ended.
  virtual bool stall_telemetry_consumer() const { return false; }
  // Once, just before the loop's first cycle: the hook run inside every cycle (real-time
  // rules apply to it), after the core's own; null for none. Also the extension's last
  // chance to prepare its backend.
  virtual CycleHook* cycle_hook(const SessionLoopContext& /*context*/) { return nullptr; }
  // The backend has been stopped (after the loop, or after referencing that moved the joints):
  // what the extension reads from it into the result (ground truth).
  virtual void backend_stopped(const BoardConfig& /*board*/, SessionResult& /*r*/) {}
  // The loop's results are in `r` (faults included), before the files are written.
  virtual void finish(SessionResult& /*r*/) {}
};

}  // namespace llrr::firmware
