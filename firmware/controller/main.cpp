// llrr-controller: the robot program. One session of the controller on the robot's SocketCAN
// backend: the session core alone, with no simulation extension, so there is no plant, no
// injected fault and no test hook in this binary (firmware/README.md, "llrr-controller").
// Exit codes: as llrr-firmware's (--help). `--check` checks the machine instead of running a
// session (firmware/package/README.md): exit 0 when every line passed, 1 otherwise.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <ctime>
#include <exception>

#include "firmware/app/session_cli.h"
#include "firmware/app/session_core.h"
#include "firmware/config/board_config.h"
#include "firmware/controller/session_dir.h"
#include "firmware/target_check/target_check.h"
#include "sim/cli/checks.h"

namespace {

constexpr const char* kProgram = "llrr-controller";

int run(int argc, char** argv) {
  using namespace llrr::firmware;
  if (wants_list_faults(argc, argv)) return list_faults(kProgram, argc, argv);
  CLI::App app{"llrr-controller: the LLRR robot program, one session on the board's SocketCAN backend"};
  SessionCoreOptions o;
  SessionCliText text{"output directory: telemetry.csv, summary.json", true};
  text.out_required = false;  // --out or --sessions-dir
  const SessionCli common = add_session_options(app, o, text);
  std::string sessions_dir;
  CLI::Option* sessions = app.add_option("--sessions-dir", sessions_dir,
                                         "write the session into a new folder DIR/<UTC start time>/ (the service's "
                                         "/var/lib/llrr/sessions) instead of --out")
                              ->excludes(common.out)
                              ->check(llrr::cli::non_empty());
  bool check = false;
  bool allow_non_rt = false;
  CLI::Option* check_flag = app.add_flag("--check", check,
                                         "check this machine against the board (CAN interface, real-time grants, CPU, "
                                         "kernel) instead of running a session: a PASS/FAIL line each; exit 0 if all pass")
                                ->excludes(common.out)
                                ->excludes(sessions);
  app.add_flag("--allow-non-rt-kernel", allow_non_rt,
               "with --check, on a bench: a kernel without PREEMPT_RT is INFO, not FAIL")
      ->needs(check_flag);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return llrr::cli::exit_for(app, e, 1);
  }
  if (check) {
    try {
      TargetCheckOptions co;
      co.require_preempt_rt = !allow_non_rt;
      const TargetCheckReport report = run_target_check(load_board_config(o.board_path), co);
      std::fputs(format_report(report).c_str(), stdout);
      return report.ok() ? 0 : 1;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: --check: %s\n", kProgram, e.what());
      return 1;
    }
  }
  if (exercise_missing(common)) {
    std::fprintf(stderr, "%s: --exercise is required (a built-in name or an exercise file), or --home alone\n",
                 kProgram);
    return 1;
  }
  if (o.out_dir.empty() && sessions_dir.empty()) {
    std::fprintf(stderr, "%s: --out DIR or --sessions-dir DIR is required\n", kProgram);
    return 1;
  }
  apply_session_options(common, o);
  o.program = kProgram;
  if (!sessions_dir.empty()) {
    try {
      o.out_dir = create_session_dir(sessions_dir, std::time(nullptr));
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", kProgram, e.what());
      return 3;
    }
  }

  o.stop_signals = install_stop_handlers();
  const SessionResult r = run_session_core(o, nullptr);
  print_session_report(r);
  print_session_reason(kProgram, r);
  return r.exit_code();
}

}  // namespace

int main(int argc, char** argv) { return llrr::cli::run_main(kProgram, run, argc, argv, 3); }
