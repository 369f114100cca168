#pragma once
// The command line that llrr-controller (the robot) and llrr-firmware (the host) share: the
// session options both have, defined once, the --list-faults table, the exit codes, the
// operator's stop signals and what is printed once a session has ended. Not real-time.
#include <CLI/CLI.hpp>
#include <atomic>
#include <string>

#include "firmware/app/session_core.h"

namespace llrr::firmware {

// What the shared options leave to be applied after parsing.
struct SessionCli {
  CLI::Option* exercise = nullptr;
  CLI::Option* out = nullptr;
  CLI::Option* guidance = nullptr;
  CLI::Option* home = nullptr;
  double guidance_percent = 0.0;
};

struct SessionCliText {
  const char* out_help;       // --out: what the directory receives
  bool realtime_default_on;   // the robot: --realtime is the default, --no-realtime for a bench in virtual time
  bool out_required = true;   // false: the program has another way to name it (llrr-controller --sessions-dir)
};

// --board, --exercise, --home, --patient, --controller, --guidance, --duration, --out,
// --realtime, --observe-after-end, --observe-after-fault and --list-faults (listed in --help;
// handled by list_faults() before parsing), writing into `o`. --exercise is not required
// here (--home alone needs none: exercise_missing() after parsing). Sets the footer to the
// exit codes.
SessionCli add_session_options(CLI::App& app, SessionCoreOptions& o, const SessionCliText& text);
// After a successful parse: neither --exercise nor --home was given (the message to raise).
bool exercise_missing(const SessionCli& cli);
// After a successful parse: --guidance into `o`.
void apply_session_options(const SessionCli& cli, SessionCoreOptions& o);

// The exit codes (SessionEnd's numbers, session_core.h) as a --help footer.
std::string exit_codes();

// `PROGRAM --list-faults [--json]`: whether it was asked for, and the run that prints the
// table (no board, no session; any other option is refused). Returns the exit code.
bool wants_list_faults(int argc, char** argv);
int list_faults(const std::string& program, int argc, char** argv);

// SIGINT / SIGTERM: counted (lock-free, async-signal-safe) into the returned counter, which
// SessionCoreOptions::stop_signals points to; the session's loop reads it once per cycle.
const std::atomic<int>* install_stop_handlers();

// Once the session has ended: the report on stdout (none for a refusal), then, unless it
// completed, "PROGRAM: session END: reason" on stderr.
void print_session_report(const SessionResult& r);
void print_session_reason(const std::string& program, const SessionResult& r);

}  // namespace llrr::firmware
