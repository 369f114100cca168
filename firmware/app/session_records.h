#pragma once
// How a session keeps its records (firmware/README.md, "Records"): the telemetry writer's
// policy for the board and the clock, and what a lost record or a failed write does to the
// session's end. Not real-time.
#include <cstddef>
#include <optional>
#include <string>

#include "firmware/app/session_core.h"
#include "firmware/config/board_config.h"
#include "firmware/telemetry/telemetry_writer.h"

namespace llrr::firmware {

// Seconds of records kept before and after every fault (fault_windows.csv).
inline constexpr double kFaultWindowBefore_s = 2.0;
inline constexpr double kFaultWindowAfter_s = 2.0;
// The writer's SCHED_FIFO priority in real time: above every ordinary process, below the
// loop (and, on a PREEMPT_RT kernel, below the interrupt threads at 50).
inline constexpr int kWriterFifoPriority = 10;

// Virtual time waits for ring space; real time never waits, and gives the writer
// kWriterFifoPriority (one below the loop's when that is lower). Fault windows sized from the
// loop rate.
void configure_records(TelemetryOptions& t, const BoardConfig& board, bool realtime);

// Real time: a ring that cannot hold twice the writer's polling period of records will
// lose some; the warning says so before the session starts.
std::optional<std::string> ring_sizing_warning(std::size_t ring_capacity, double rate_hz);

// "N of M telemetry records lost (ring full) at t = a..b s, ..." or empty when none.
std::string describe_telemetry_loss(const SessionResult& r);

// Lost records: a warning (stderr, summary.json) and, for a session that otherwise
// completed, the end kTelemetryLost (exit 5). A fault or a refusal keeps its own end.
void note_telemetry_loss(SessionResult& r);

// An output that could not be written: the error on stderr, in warnings, and the end
// kError (exit 3) unless the session was refused or ended in a fault.
void note_write_failure(SessionResult& r, const std::string& error);

}  // namespace llrr::firmware
