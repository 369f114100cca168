#include "firmware/app/session_cli.h"

#include <csignal>
#include <cstdio>

#include "firmware/app/fault_table.h"
#include "firmware/app/session_report.h"
#include "sim/cli/checks.h"
#include "sim/cli/number_text.h"

namespace llrr::firmware {
namespace {

std::atomic<int> g_stop_signals{0};
static_assert(std::atomic<int>::is_always_lock_free);
extern "C" void on_stop_signal(int) { g_stop_signals.fetch_add(1, std::memory_order_relaxed); }

}  // namespace

std::string exit_codes() {
  return cli::exit_codes_footer({
      {0, "completed as planned"},
      {1, "refused: bad arguments, board, exercise or controller (nothing was enabled, nothing moved)"},
      {2, "ended by a latched fault"},
      {3, "other error (files, the session's time cap, internal)"},
      {4, "stopped by SIGINT/SIGTERM: a controlled stop, then the drives off (a second signal: off at once)"},
      {5, "completed, but telemetry records were lost (see Records in firmware/README.md)"},
  });
}

SessionCli add_session_options(CLI::App& app, SessionCoreOptions& o, const SessionCliText& text) {
  SessionCli c;
  app.footer(exit_codes());
  app.add_option("--board", o.board_path, "board file, e.g. boards/sim/board.yaml")->required()->check(cli::non_empty());
  c.exercise = app.add_option("--exercise", o.exercise, "built-in exercise (cpm-knee, gait, ...) or an exercise YAML file")
                   ->check(cli::non_empty());
  c.out = app.add_option("--out", o.out_dir, text.out_help)->check(cli::non_empty());
  if (text.out_required) c.out->required();
  app.add_option("--duration", o.duration_s, "end the session (with a soft stop) after S seconds")
      ->check(cli::finite_in(0.001, 86400.0));
  app.add_option("--observe-after-end", o.observe_after_end_s,
                 "keep the loop running S seconds once the drives went off at the end of a session (after the rest "
                 "move and the lowering), so the record (and on the plant summary.json's truth) shows what the leg "
                 "does then; [0, 30], default 0")
      ->check(cli::finite_in(0.0, 30.0));
  app.add_option("--observe-after-fault", o.observe_after_fault_s,
                 "keep the loop running S seconds once a fault has latched (after its controlled stop), the drives as "
                 "the reaction leaves them, so the record shows the aftermath; (0, 30], default 0.2")
      ->check(CLI::Validator(
          [](std::string& value) -> std::string {
            const cli::ParsedNumber n = cli::parse_number_text(value);
            if (n.status != cli::NumberStatus::kFinite) return cli::number_problem(value, n);
            if (!(n.value > 0.0 && n.value <= 30.0)) return "'" + value + "' is not in (0, 30]";
            return {};
          },
          "NUMBER in (0, 30]"));
  if (text.realtime_default_on) {
    o.realtime = true;
    app.add_flag("--realtime,!--no-realtime", o.realtime,
                 "pace on the monotonic clock at SCHED_FIFO (the default); --no-realtime: virtual time, for a bench "
                 "whose bus cannot keep the board's rate (e.g. vcan in a VM)")
        ->default_str("on");
  } else {
    app.add_flag("--realtime", o.realtime, "pace on the monotonic clock (real time) instead of virtual time");
  }
  c.home = app.add_flag("--home", o.home,
                        "home the joints against their end stops first (a commissioning board without joint sensors, "
                        "incremental encoders); alone, without --exercise, the session ends once homed");
  app.add_option("--patient", o.patient_path,
                 "patient profile (boards/patients/*.yaml); default: the reference patient (built in)")
      ->check(cli::non_empty());
  app.add_option("--controller", o.controller, "override the board's controller")
      ->check(CLI::IsMember({"pid", "computed-torque", "impedance"}));
  c.guidance = app.add_option("--guidance", c.guidance_percent,
                              "impedance controller only: assist level in percent (0 = transparent, 100 = full guidance)")
                   ->check(cli::finite_in(0.0, 100.0));
  // Only listed here: list_faults() runs it before this parser sees the command line.
  static bool unused = false;
  app.add_flag("--list-faults", unused,
               "print every fault code with its stop category, scope, reaction and reset rule, and exit "
               "(--json: as JSON); takes no other option");
  return c;
}

bool exercise_missing(const SessionCli& c) { return !*c.exercise && !*c.home; }

void apply_session_options(const SessionCli& c, SessionCoreOptions& o) {
  if (c.guidance != nullptr && *c.guidance) o.guidance_percent = c.guidance_percent;
}

bool wants_list_faults(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--list-faults") return true;
  }
  return false;
}

int list_faults(const std::string& program, int argc, char** argv) {
  CLI::App app{program + " --list-faults: every fault code, its stop category, scope, reaction and reset rule"};
  bool list = false, json = false;
  app.add_flag("--list-faults", list, "print the fault table and exit");
  app.add_flag("--json", json, "as JSON");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return cli::exit_for(app, e, 1);
  }
  std::fputs((json ? fault_table_json() : fault_table_text()).c_str(), stdout);
  return 0;
}

const std::atomic<int>* install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // the writer thread's and the loop's calls carry on
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  return &g_stop_signals;
}

void print_session_report(const SessionResult& r) {
  if (r.end != SessionEnd::kRefused) std::fputs(format_session_report(r).c_str(), stdout);
}

void print_session_reason(const std::string& program, const SessionResult& r) {
  if (r.end != SessionEnd::kCompleted) {
    std::fprintf(stderr, "%s: session %s: %s\n", program.c_str(), session_end_name(r.end), r.reason.c_str());
  }
}

}  // namespace llrr::firmware
