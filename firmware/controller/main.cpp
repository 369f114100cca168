// llrr-controller: the robot program. One session of the controller on the robot's SocketCAN
// backend: the session core alone, with no simulation extension, so there is no plant, no
// injected fault and no test hook in this binary (firmware/README.md, "llrr-controller").
// Exit codes: as llrr-firmware's (--help).
#include <CLI/CLI.hpp>
#include <cstdio>

#include "firmware/app/session_cli.h"
#include "firmware/app/session_core.h"
#include "sim/cli/checks.h"

namespace {

constexpr const char* kProgram = "llrr-controller";

int run(int argc, char** argv) {
  using namespace llrr::firmware;
  if (wants_list_faults(argc, argv)) return list_faults(kProgram, argc, argv);
  CLI::App app{"llrr-controller: the LLRR robot program, one session on the board's SocketCAN backend"};
  SessionCoreOptions o;
  const SessionCli common = add_session_options(app, o, {"output directory: telemetry.csv, summary.json", true});
  common.exercise->required();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return llrr::cli::exit_for(app, e, 1);
  }
  apply_session_options(common, o);
  o.program = kProgram;

  o.stop_signals = install_stop_handlers();
  const SessionResult r = run_session_core(o, nullptr);
  print_session_report(r);
  print_session_reason(kProgram, r);
  return r.exit_code();
}

}  // namespace

int main(int argc, char** argv) { return llrr::cli::run_main(kProgram, run, argc, argv, 3); }
