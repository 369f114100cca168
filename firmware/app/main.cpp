// llrr-firmware: runs one session of the controller against the backend of a board file.
// Exit codes: exit_codes() below (also in --help and firmware/README.md).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "sim/cli/checks.h"
#include "sim/cli/number_text.h"
#include "firmware/app/fault_table.h"
#include "firmware/app/injection.h"
#include "firmware/app/report_tool.h"
#include "firmware/app/session.h"
#include "firmware/app/session_report.h"
#include "firmware/plant_backend/plant_backend.h"

namespace {

// SIGINT / SIGTERM received so far. Lock-free, so the handler only does what is
// async-signal-safe; the session's loop reads it once per cycle.
std::atomic<int> g_stop_signals{0};
static_assert(std::atomic<int>::is_always_lock_free);
extern "C" void on_stop_signal(int) { g_stop_signals.fetch_add(1, std::memory_order_relaxed); }

void install_stop_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;  // the writer thread's and the loop's calls carry on
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

// SessionEnd's numbers (session.h), and the codes main() adds.
std::string exit_codes() {
  return llrr::cli::exit_codes_footer({
      {0, "completed as planned"},
      {1, "refused: bad arguments, board, exercise or controller (nothing was enabled, nothing moved)"},
      {2, "ended by a latched fault"},
      {3, "other error (files, the session's time cap, internal)"},
      {4, "stopped by SIGINT/SIGTERM: a controlled stop, then the drives off (a second signal: off at once)"},
      {5, "completed, but telemetry records were lost (see Records in firmware/README.md)"},
  });
}

// llrr-firmware --list-faults [--json]: the table alone, no board or session.
int list_faults(int argc, char** argv) {
  CLI::App app{"llrr-firmware --list-faults: every fault code, its stop category, scope, reaction and reset rule"};
  bool list = false, json = false;
  app.add_flag("--list-faults", list, "print the fault table and exit");
  app.add_flag("--json", json, "as JSON");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return llrr::cli::exit_for(app, e, 1);
  }
  std::fputs((json ? llrr::firmware::fault_table_json() : llrr::firmware::fault_table_text()).c_str(), stdout);
  return 0;
}

int run(int argc, char** argv) {
  using namespace llrr::firmware;
  for (int i = 1; i < argc; ++i) {
    if (std::string(argv[i]) == "--list-faults") return list_faults(argc, argv);
  }
  CLI::App app{"llrr-firmware: the LLRR controller, one session against the board's backend"};
  SessionOptions o;
  std::vector<std::string> injects;
  std::vector<std::string> torques;
  std::string start_q;
  bool no_plots = false;
  double guidance_percent = 0.0;
  app.footer(exit_codes());
  app.add_option("--board", o.board_path, "board file, e.g. boards/sim/board.yaml")
      ->required()
      ->check(llrr::cli::non_empty());
  CLI::Option* exercise_opt =
      app.add_option("--exercise", o.exercise,
                     "built-in exercise (cpm-knee, gait, ...) or an exercise YAML file (required unless --home)")
          ->check(llrr::cli::non_empty());
  app.add_flag("--home", o.home,
               "home the joints against their end stops first (a commissioning board without joint sensors, "
               "incremental encoders); alone, without --exercise, the session ends once homed");
  app.add_option("--out", o.out_dir, "output directory: telemetry.csv, summary.json, PNG plots")
      ->required()
      ->check(llrr::cli::non_empty());
  app.add_option("--duration", o.duration_s, "end the session (with a soft stop) after S seconds")
      ->check(llrr::cli::finite_in(0.001, 86400.0));
  app.add_option("--observe-after-fault", o.observe_after_fault_s,
                 "keep the loop running S seconds once a fault has latched (after its controlled stop), the drives as "
                 "the reaction leaves them, so the record shows the aftermath; (0, 30], default 0.2")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            const llrr::cli::ParsedNumber n = llrr::cli::parse_number_text(text);
            if (n.status != llrr::cli::NumberStatus::kFinite) return llrr::cli::number_problem(text, n);
            if (!(n.value > 0.0 && n.value <= 30.0)) return "'" + text + "' is not in (0, 30]";
            return {};
          },
          "NUMBER in (0, 30]"));
  app.add_flag("--realtime", o.realtime, "pace on the monotonic clock (real time) instead of virtual time");
  app.add_option("--inject", injects,
                 "FAULT@T: encoder-jump:JOINT, encoder-freeze:JOINT, drive-fault:JOINT, overcurrent:JOINT, "
                 "estop, overruns:N, stall:MS, joint-sensor-stuck:JOINT, joint-sensor-jump:JOINT:DEG, "
                 "joint-sensor-noise:JOINT:DEG[:S] (repeatable)");
  app.add_option("--patient-torque", torques, "JOINT:NM@T: a step of external torque from T on (repeatable)");
  app.add_option("--patient", o.patient_path,
                 "patient profile (boards/patients/*.yaml); default: the reference patient (built in)")
      ->check(llrr::cli::non_empty());
  app.add_option("--world", o.world, "plant backend: the world file to simulate, instead of the board's backend.plant.world")
      ->check(llrr::cli::non_empty());
  CLI::Option* start_q_opt =
      app.add_option("--start-q-deg", start_q, "H,K,A: plant backend: start the limb here (model degrees), whatever the "
                                               "board or the world say");
  app.add_option("--controller", o.controller, "override the board's controller")
      ->check(CLI::IsMember({"pid", "computed-torque", "impedance"}));
  CLI::Option* guidance =
      app.add_option("--guidance", guidance_percent,
                     "impedance controller only: assist level in percent (0 = transparent, 100 = full guidance)")
          ->check(llrr::cli::finite_in(0.0, 100.0));
  app.add_flag("--no-plots", no_plots, "do not run llrr-report on the session folder (PNG plots, report.html)");
  bool unused = false;
  app.add_flag("--list-faults", unused,
               "print every fault code with its stop category, scope, reaction and reset rule, and exit "
               "(--json: as JSON); takes no other option");
  try {
    app.parse(argc, argv);
    for (const std::string& s : injects) o.injections.push_back(parse_injection(s));
    for (const std::string& s : torques) o.patient_torques.push_back(parse_patient_torque(s));
    if (*start_q_opt) o.start_q_deg = parse_start_q_deg(start_q);
    if (!*exercise_opt && !o.home) throw CLI::RequiredError("--exercise (or --home alone, to home the joints)");
  } catch (const CLI::ParseError& e) {
    return llrr::cli::exit_for(app, e, 1);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "llrr-firmware: %s\n", e.what());
    return 1;
  }
  o.plots = !no_plots;
  if (*guidance) o.guidance_percent = guidance_percent;

  install_stop_handlers();
  o.stop_signals = &g_stop_signals;
  const SessionResult r = run_session(o);
  if (r.end != SessionEnd::kRefused) std::fputs(format_session_report(r).c_str(), stdout);
  // Plots only of a telemetry.csv this session wrote (never of a stale one).
  const std::string csv = (std::filesystem::path(o.out_dir) / "telemetry.csv").string();
  if (o.plots && r.cycles > 0 && std::find(r.files.begin(), r.files.end(), csv) != r.files.end()) {
    if (const std::string w = run_report_tool(o.out_dir); !w.empty()) std::fprintf(stderr, "llrr-firmware: warning: %s\n", w.c_str());
  }
  if (r.end != SessionEnd::kCompleted) {
    std::fprintf(stderr, "llrr-firmware: session %s: %s\n", session_end_name(r.end), r.reason.c_str());
  }
  return r.exit_code();
}

}  // namespace

int main(int argc, char** argv) { return llrr::cli::run_main("llrr-firmware", run, argc, argv, 3); }
